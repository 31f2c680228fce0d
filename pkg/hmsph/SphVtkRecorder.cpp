#include "SphVtkRecorder.hpp"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace yade {

void SphVtkRecorder::postLoad() {
    if (fileName.empty()) throw std::invalid_argument("SphVtkRecorder.fileName must not be empty");
    if (iterPeriod < 0)
        throw std::invalid_argument("SphVtkRecorder.iterPeriod must be >= 0, got " + std::to_string(iterPeriod));
    if (!(std::isfinite(virtPeriod) && virtPeriod >= 0))
        throw std::invalid_argument("SphVtkRecorder.virtPeriod must be >= 0, got " + std::to_string(virtPeriod));
}

void SphVtkRecorder::action() {
    const bool byIter = iterPeriod > 0 && scene->iter % iterPeriod == 0;
    const bool byTime = virtPeriod > 0 && (lastTime < 0 || scene->time - lastTime >= virtPeriod);
    if (byIter || byTime) write();
}

namespace {
vtkNew<vtkDoubleArray> array(const char* name, int components) {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name);
    a->SetNumberOfComponents(components);
    return a;
}
vtkNew<vtkIntArray> intArray(const char* name) {
    vtkNew<vtkIntArray> a;
    a->SetName(name);
    return a;
}
} // namespace

std::string SphVtkRecorder::write() {
    static const int shapeIndex = SphParticle().getClassIndex();
    static const int stateIndex = FracturingSphState().getClassIndex();
    std::ostringstream name;
    name << fileName << std::setw(8) << std::setfill('0') << scene->iter << ".vtu";
    const std::filesystem::path path(name.str());
    if (path.has_parent_path()) {
        std::error_code ec;
        std::filesystem::create_directories(path.parent_path(), ec);
        if (ec)
            throw std::runtime_error("SphVtkRecorder: cannot create the directory of fileName '" + fileName +
                                     "': " + ec.message());
    }

    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble(); // displacements are small next to positions
    vtkNew<vtkCellArray> cells;
    auto id = intArray("id"), isBoundary = intArray("boundary"), fullFractures = intArray("fullFractures"),
         crackActive = intArray("crackActive"), cracked = intArray("cracked");
    auto damage = array("damage", 1), maxDamage = array("maxDamage", 1), opening = array("crackOpening", 1),
         vonMises = array("vonMises", 1), pressure = array("pressure", 1), shrinkage = array("shrinkage", 1),
         rho = array("rho", 1), radius = array("radius", 1), water = array("waterContent", 1);
    auto normal = array("crackNormal", 3), lastNormal = array("lastFractureNormal", 3), jump = array("jump", 3),
         velocity = array("velocity", 3), displacement = array("displacement", 3), stress = array("stress", 9);
    for (const shared_ptr<Body>& b : scene->bodies->body) {
        if (!b || !b->shape || b->shape->getClassIndex() != shapeIndex || !b->state ||
            b->state->getClassIndex() != stateIndex)
            continue;
        const auto& s = static_cast<const FracturingSphState&>(*b->state);
        if (s.isBoundary && !boundary) continue;
        const vtkIdType k = points->InsertNextPoint(s.pos[0], s.pos[1], s.pos[2]);
        cells->InsertNextCell(1, &k);
        id->InsertNextValue(b->id);
        isBoundary->InsertNextValue(s.isBoundary);
        fullFractures->InsertNextValue(s.fullFractures);
        crackActive->InsertNextValue(s.crackActive);
        cracked->InsertNextValue(s.maxDamage > 0 || s.fullFractures > 0);
        damage->InsertNextValue(s.damage);
        maxDamage->InsertNextValue(s.maxDamage);
        opening->InsertNextValue(s.crackOpening());
        const Matrix3r dev = s.stress - s.stress.trace() / 3 * Matrix3r::Identity();
        vonMises->InsertNextValue(std::sqrt(1.5 * dev.cwiseProduct(dev).sum()));
        pressure->InsertNextValue(-s.stress.trace() / 3);
        shrinkage->InsertNextValue(s.shrinkage);
        rho->InsertNextValue(s.rho);
        water->InsertNextValue(s.waterContent);
        radius->InsertNextValue(static_cast<const Sphere&>(*b->shape).radius);
        normal->InsertNextTuple(s.crackNormal.data());
        lastNormal->InsertNextTuple(s.lastFractureNormal.data());
        jump->InsertNextTuple(s.jump.data());
        velocity->InsertNextTuple(s.vel.data());
        const Vector3r u = s.pos - s.refPos;
        displacement->InsertNextTuple(u.data());
        double t[9];
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) t[3 * i + j] = s.stress(i, j);
        stress->InsertNextTuple(t);
    }
    vtkNew<vtkUnstructuredGrid> grid;
    grid->SetPoints(points);
    grid->SetCells(VTK_VERTEX, cells);
    vtkPointData* pd = grid->GetPointData();
    for (vtkDataArray* a :
         {(vtkDataArray*)id.Get(),           (vtkDataArray*)isBoundary.Get(), (vtkDataArray*)fullFractures.Get(),
          (vtkDataArray*)crackActive.Get(),  (vtkDataArray*)cracked.Get(),    (vtkDataArray*)damage.Get(),
          (vtkDataArray*)maxDamage.Get(),    (vtkDataArray*)opening.Get(),    (vtkDataArray*)vonMises.Get(),
          (vtkDataArray*)pressure.Get(),     (vtkDataArray*)shrinkage.Get(),  (vtkDataArray*)rho.Get(),
          (vtkDataArray*)water.Get(),        (vtkDataArray*)radius.Get(),     (vtkDataArray*)normal.Get(),
          (vtkDataArray*)lastNormal.Get(),   (vtkDataArray*)jump.Get(),       (vtkDataArray*)velocity.Get(),
          (vtkDataArray*)displacement.Get(), (vtkDataArray*)stress.Get()})
        pd->AddArray(a);
    pd->SetActiveScalars("damage");

    vtkNew<vtkXMLUnstructuredGridWriter> writer;
    writer->SetFileName(path.c_str());
    writer->SetInputData(grid);
    writer->SetDataModeToAppended();
    writer->SetCompressorTypeToZLib();
    if (writer->Write() != 1) throw std::runtime_error("SphVtkRecorder: VTK could not write '" + path.string() + "'");

    ++nDone;
    lastTime = scene->time;
    if (iters.empty() || iters.back() != scene->iter) {
        iters.push_back(scene->iter);
        times.push_back(scene->time);
    }
    writeIndex();
    return path.string();
}

void SphVtkRecorder::writeIndex() const {
    // The .pvd collection is an index of the .vtu files (file name and time), not data.
    const std::filesystem::path index(fileName + "series.pvd");
    std::ofstream out(index);
    if (!out) throw std::runtime_error("SphVtkRecorder: cannot write '" + index.string() + "'");
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
    out.precision(12);
    for (std::size_t i = 0; i < iters.size(); ++i) {
        std::ostringstream f;
        f << std::filesystem::path(fileName).filename().string() << std::setw(8) << std::setfill('0') << iters[i]
          << ".vtu";
        out << "  <DataSet timestep=\"" << times[i] << "\" part=\"0\" file=\"" << f.str() << "\"/>\n";
    }
    out << "</Collection>\n</VTKFile>\n";
}

} // namespace yade

HMSPH_REGISTER(SphVtkRecorder)
