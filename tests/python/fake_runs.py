"""The summary.json of a run, faked for the study scripts' tests (only the fields they
read): a bar or disc of thickness h [mm] with n cracks."""


def fake_summary(
    kind, h, n, *, spacing_mm=None, cif=0.1, length=None, duration=0.3, angle=1.0, lattice=0.0, damping=0.6
):
    area = 0.25 * 0.03 if kind == "bar" else 3.2e-3
    sp = 0.25 / (n + 1) if spacing_mm is None else spacing_mm * 1e-3
    return {
        "particles": 100,
        "fixed_particles": 50,
        "time_steps": 10,
        "wall_time_s": 1.0,
        "peak_memory_mb": 1.0,
        "parameters": {
            "threads": 2,
            "spacing": 0.002,
            "duration": duration,
            "damping": damping,
            "lattice_angle": lattice,
        },
        "first_crack_shrinkage": -0.003,
        "full_fractures": 5,
        "measures": {
            "n_transverse_cracks": n if kind == "bar" else None,
            "transverse_spacing_mean_m": sp if kind == "bar" else None,
            "transverse_angle_mean_deg": angle if kind == "bar" else None,
            "transverse_angle_max_deg": 2 * angle if kind == "bar" else None,
            "transverse_angle_signed_mean_deg": 0.5 * angle if kind == "bar" else None,
            "orientation": {"axis_fraction": 0.5},
            "n_segments": n,
            "n_junctions": 0,
            "n_clods": n + 1,
            "crack_intensity_factor": cif,
            "total_crack_length_m": 0.03 * n if length is None else length,
            "total_area_m2": area,
            "crack_depth_mean_m": h * 1e-3,
        },
    }
