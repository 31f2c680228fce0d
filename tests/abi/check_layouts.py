#!/usr/bin/python3
"""Checks hmsph's hand-written YADE declarations against the measured ABI facts.

clang compiles every declared class with its record and vtable layouts dumped, and
each class of pkg/hmsph/yade/abi-facts/layouts.txt and vtables.txt that hmsph
declares is compared with the dump: base classes and members (offset, name, type),
sizeof, dsize and alignment, and every vtable slot (which function, in which
order). Any difference fails the test and is printed.

Usage: check_layouts.py CLANGXX PKG_DIR FACTS_DIR [extra clang args...]
"""
import re
import subprocess
import sys
import tempfile
from pathlib import Path

HEADERS = [
    "Bound",
    "Engine",
    "Functor",
    "Interaction",
    "Material",
    "Omega",
    "Scene",
    "Shape",
    "State",
    "Body",
]
# Classes with a vtable whose layout the dump must contain (a virtual call forces it).
POLYMORPHIC = [
    "Factorable",
    "Serializable",
    "Indexable",
    "Shape",
    "Sphere",
    "Material",
    "ElastMat",
    "FrictMat",
    "State",
    "Bound",
    "Aabb",
    "IGeom",
    "IPhys",
    "Interaction",
    "Body",
    "BodyContainer",
    "InteractionContainer",
    "Scene",
    "Engine",
    "GlobalEngine",
    "Functor",
    "BoundFunctor",
    "IGeomFunctor",
    "IPhysFunctor",
    "LawFunctor",
    "ClassFactory",
]
# Records without vtables (layout only).
PLAIN = ["ForceContainer", "Omega"]


def parse_records(text):
    """{class: {'lines': [(offset, what)], 'size': '...'}} for the depth-0/1 lines of each record."""
    records, current = {}, None
    for line in text.splitlines():
        m = re.match(r"^\s*(\d+) \|( *)(.*)$", line)
        if m:
            offset, indent, what = int(m.group(1)), len(m.group(2)), m.group(3).strip()
            if indent == 1 and offset == 0 and what.startswith(("class yade::", "struct yade::")):
                name = what.split()[1].replace("yade::", "")
                current = name if name not in records else None
                if current:
                    records[current] = {"lines": [], "size": None}
                continue
            if current and indent == 3:
                records[current]["lines"].append((offset, what))
            continue
        m = re.match(r"^\s*\| \[(sizeof=\d+, dsize=\d+, align=\d+),?", line)
        if m and current:
            records[current]["size"] = m.group(1)
            current = None
    return records


def parse_vtables(text):
    tables, current = {}, None
    for line in text.splitlines():
        m = re.match(r"^Vtable for '([^']+)' \((\d+) entries\)", line)
        if m:
            name = m.group(1).replace("yade::", "")
            current = name if name not in tables else None
            if current:
                tables[current] = []
            continue
        m = re.match(r"^\s*(\d+) \| (.*)$", line)
        if m and current is not None:
            tables[current].append(m.group(2).strip())
            continue
        # "-- (...) vtable address --" and "[this adjustment ...]" annotate the slots
        if not line.strip() or not line.strip().startswith(("--", "[")):
            current = None
    return tables


TYPE_ALIASES = [
    (r"\bconst class BodyContainer::ContainerT \*", "const vector<shared_ptr<Body>> *"),
    (r"\bclass Body::id_t\b", "int"),
    (r"\bBody::id_t\b", "int"),
    (r"\bid_t\b", "int"),
    (r"\byade::mask_t\b", "int"),
    (r"\bmask_t\b", "int"),
    (r"\byade::Real\b", "double"),
    (r"\bReal\b", "double"),
    (r"\byade::Vector3r\b", "Matrix<double, 3, 1, 0>"),
    (r"\bVector3r\b", "Matrix<double, 3, 1, 0>"),
    (r"\byade::Quaternionr\b", "Quaternion<double, 0>"),
    (r"\bQuaternionr\b", "Quaternion<double, 0>"),
    (r"\bSe3r\b", "Se3<double>"),
    (r"\bMapId2IntrT\b", "map<int, shared_ptr<Interaction>>"),
    (r"\bstruct TimingInfo\b", "TimingInfo"),
]


def norm(s):
    s = re.sub(r"\[(_?DispatchType1|ResultType|FunctorType) = .*\]$", "", s)
    for pat, rep in TYPE_ALIASES:
        s = re.sub(pat, rep, s)
    s = re.sub(r"\b(class|struct|enum) ", "", s)
    s = re.sub(r"(::)?\b(yade|std|boost|Eigen|__cxx11)::", "", s)
    s = re.sub(r"::\b", "::", s)
    s = re.sub(r"^::|(?<=[\s(<,&*])::", "", s)
    s = s.replace("basic_string<char>", "string").replace(
        "basic_string<char, char_traits<char>, allocator<char>>", "string"
    )
    s = re.sub(r",\s*allocator<[^<>]*(<[^<>]*(<[^<>]*>)?[^<>]*>)?[^<>]*>", "", s)
    s = re.sub(r"\s+", " ", s).replace("> >", ">>").replace("> >", ">>").strip()
    return s


def split_member(what):
    """'type name' -> (type, name); bases and vptr lines are kept whole."""
    if "(primary base)" in what or "(base)" in what or "vtable pointer" in what:
        return what, ""
    m = re.match(r"^(.*\S)\s+(\w+)$", what)
    return (m.group(1), m.group(2)) if m else (what, "")


def compare(facts_records, mine_records, facts_vt, mine_vt):
    problems, checked = [], []
    for cls in POLYMORPHIC + PLAIN:
        if cls not in facts_records:
            continue
        if cls not in mine_records:
            problems.append(f"{cls}: no record layout in the dump of hmsph's declarations")
            continue
        f, m = facts_records[cls], mine_records[cls]
        if f["size"] != m["size"]:
            problems.append(f"{cls}: {m['size']} in hmsph, {f['size']} in libyade")
        fl, ml = f["lines"], m["lines"]
        for i in range(max(len(fl), len(ml))):
            fo, fw = fl[i] if i < len(fl) else (None, "<missing>")
            mo, mw = ml[i] if i < len(ml) else (None, "<missing>")
            ftype, fname = split_member(fw)
            mtype, mname = split_member(mw)
            if fo != mo or fname != mname:
                problems.append(f"{cls}: member {i}: hmsph has '{mw}' at {mo}, libyade has '{fw}' at {fo}")
                continue
            opaque = "Opaque<" in mtype
            if not opaque and "unnamed" not in ftype and norm(ftype) != norm(mtype):
                problems.append(
                    f"{cls}: member '{fname}' at {fo}: hmsph type '{norm(mtype)}', "
                    f"libyade type '{norm(ftype)}'"
                )
        if cls in facts_vt:
            if cls not in mine_vt:
                problems.append(f"{cls}: no vtable in the dump of hmsph's declarations")
            else:
                fv, mv = facts_vt[cls], mine_vt[cls]
                if len(fv) != len(mv):
                    problems.append(f"{cls}: vtable has {len(mv)} entries in hmsph, {len(fv)} in libyade")
                for i, (a, b) in enumerate(zip(fv, mv)):
                    if norm(a) != norm(b):
                        problems.append(f"{cls}: vtable slot {i}: hmsph '{norm(b)}', libyade '{norm(a)}'")
        checked.append(cls)
    return problems, checked


def main():
    clang, pkg, facts = sys.argv[1], Path(sys.argv[2]), Path(sys.argv[3])
    extra = sys.argv[4:]
    src = "".join(f"#include <hmsph/yade/{h}.hpp>\n" for h in HEADERS)
    src += "namespace yade {\ntemplate <class T> std::string touch(T* p) { return p->getClassName(); }\n"
    src += "void touchIndexable(Indexable* p) { p->getClassIndex(); }\n"
    src += "".join(f"template std::string touch({c}*);\n" for c in POLYMORPHIC if c not in ("Indexable",))
    src += "".join(f"static_assert(sizeof({c}) > 0);\n" for c in PLAIN)
    src += "}\n"
    with tempfile.TemporaryDirectory() as tmp:
        tu = Path(tmp) / "abi_dump.cpp"
        tu.write_text(src)
        cmd = [
            clang,
            "-std=c++17",
            "-c",
            "-o",
            "/dev/null",
            "-Xclang",
            "-fdump-record-layouts",
            "-Xclang",
            "-fdump-vtable-layouts",
            f"-I{pkg}",
            str(tu),
        ] + extra
        res = subprocess.run(cmd, capture_output=True, text=True)
        if res.returncode != 0:
            print(res.stderr)
            sys.exit("clang could not compile hmsph's declarations")
        dump = res.stdout
    facts_records = parse_records((facts / "layouts.txt").read_text())
    facts_vt = parse_vtables((facts / "vtables.txt").read_text())
    problems, checked = compare(facts_records, parse_records(dump), facts_vt, parse_vtables(dump))
    print(f"compared {len(checked)} classes with libyade's measured layouts: {', '.join(checked)}")
    missing = [c for c in POLYMORPHIC + PLAIN if c not in checked]
    if missing:
        problems.append("declared but absent from the facts (cannot be checked): " + ", ".join(missing))
    for p in problems:
        print("MISMATCH", p)
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
