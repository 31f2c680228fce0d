// The registration helper: a plugin class is declared once and becomes a full YADE
// class (ClassFactory, class index, yade.wrapper with keyword constructor, attribute
// properties with docstrings, dict(), updateAttrs, O.save/O.load).
//
// Usage, in the class body:
//
//     class FooMat : public yade::FrictMat {
//     public:
//         yade::Real strength = 740; // default value of the attribute
//         FooMat() { createIndex(); }
//         HMSPH_CLASS(FooMat, FrictMat, "What FooMat is.")
//         HMSPH_INDEXABLE(FooMat, FrictMat)        // only in Shape/Material/State/Bound/IGeom/IPhys families
//         template <class V> static void attributes(V& v)
//         {
//             v(&FooMat::strength, "strength", "Tensile strength [Pa].");
//             // optional last argument: hmsph::reg::ReadOnly, hmsph::reg::NoSave
//         }
//         void postLoad();                         // optional: runs after construction, updateAttrs,
//                                                  // every attribute assignment and loading
//         template <class C> static void pyExtras(C& cls); // optional: more Python methods
//         static void hmsphBeforeAccess();         // optional: runs before an attribute is read or
//                                                  // set from Python, before dict() and a save
//     };
//
// and once, in a .cpp file, at namespace scope outside any namespace:
//
//     HMSPH_REGISTER(FooMat)
#pragma once
#include "Core.hpp"
#include "Omega.hpp"

#include <boost/archive/binary_iarchive.hpp>
#include <boost/archive/binary_oarchive.hpp>
#include <boost/archive/xml_iarchive.hpp>
#include <boost/archive/xml_oarchive.hpp>
#include <boost/python/make_constructor.hpp>
#include <boost/python/raw_function.hpp>
#include <boost/serialization/array_wrapper.hpp>
#include <boost/serialization/base_object.hpp>
#include <boost/serialization/export.hpp>
#include <boost/serialization/nvp.hpp>
#include <boost/serialization/shared_ptr.hpp>
#include <boost/serialization/string.hpp>
#include <boost/serialization/vector.hpp>
#include <cmath>
#include <limits>
#include <sstream>
#include <type_traits>

namespace hmsph {
namespace reg {

namespace bp = boost::python;
using boost::shared_ptr;
using yade::Matrix3r;
using yade::Real;
using yade::Vector3i;
using yade::Vector3r;

// Attribute flags (the optional last argument of an attribute declaration).
enum Flags : unsigned { Default = 0, ReadOnly = 1, NoSave = 2 };

// Raises a Python exception of the given type; the message names the attribute.
[[noreturn]] void raise(PyObject* type, const std::string& message);
std::string pyTypeName(const bp::object& o);

// ---- how each attribute type crosses to and from Python, and into archives ----
template <class T, class Enable = void>
struct Codec; // only the types below are allowed

bool pyIsReal(PyObject* o);
bool pyIsInteger(PyObject* o);

template <>
struct Codec<Real> {
    static constexpr const char* expected = "a float";
    static bp::object get(const Real& v) { return bp::object(v); }
    static bool set(Real& m, const bp::object& o) {
        if (!pyIsReal(o.ptr())) return false;
        m = PyFloat_AsDouble(o.ptr());
        return true;
    }
    static std::string show(const Real& v) {
        std::ostringstream s;
        s.precision(17);
        s << v;
        return s.str();
    }
};

template <class I>
struct Codec<I, std::enable_if_t<std::is_integral_v<I> && !std::is_same_v<I, bool>>> {
    static constexpr const char* expected = "an integer";
    static bp::object get(const I& v) { return bp::object(v); }
    static bool set(I& m, const bp::object& o) {
        if (!pyIsInteger(o.ptr())) return false;
        bp::extract<long long> e(o);
        if (!e.check()) return false;
        long long v = e();
        if (v < (long long)std::numeric_limits<I>::min() ||
            (v > 0 && (unsigned long long)v > (unsigned long long)std::numeric_limits<I>::max()))
            return false;
        m = static_cast<I>(v);
        return true;
    }
    static std::string show(const I& v) { return std::to_string(v); }
};

template <>
struct Codec<bool> {
    static constexpr const char* expected = "a bool";
    static bp::object get(const bool& v) { return bp::object(v); }
    static bool set(bool& m, const bp::object& o) {
        if (!PyBool_Check(o.ptr()) && !pyIsInteger(o.ptr())) return false;
        m = PyObject_IsTrue(o.ptr()) == 1;
        return true;
    }
    static std::string show(const bool& v) { return v ? "True" : "False"; }
};

template <>
struct Codec<std::string> {
    static constexpr const char* expected = "a str";
    static bp::object get(const std::string& v) { return bp::object(v); }
    static bool set(std::string& m, const bp::object& o) {
        if (!PyUnicode_Check(o.ptr())) return false;
        m = bp::extract<std::string>(o)();
        return true;
    }
    static std::string show(const std::string& v) { return "'" + v + "'"; }
};

// Fixed-size Eigen vectors and matrices: from minieigen objects or (nested) sequences.
template <class M>
struct Codec<M, std::enable_if_t<std::is_base_of_v<Eigen::MatrixBase<M>, M>>> {
    static constexpr const char* expected =
        M::ColsAtCompileTime == 1 ? "a vector (sequence of numbers)" : "a matrix (nested sequence of numbers)";
    static bp::object get(const M& v) { return bp::object(v); }
    static bool set(M& m, const bp::object& o) {
        bp::extract<M> direct(o);
        if (direct.check()) {
            m = direct();
            return true;
        }
        if (!PySequence_Check(o.ptr()) || PyUnicode_Check(o.ptr())) return false;
        const Py_ssize_t rows = M::RowsAtCompileTime, cols = M::ColsAtCompileTime;
        if (bp::len(o) != rows) return false;
        M out;
        for (Py_ssize_t i = 0; i < rows; ++i) {
            bp::object row = o[i];
            if (cols == 1) {
                if (!readScalar(row, out(i, 0))) return false;
                continue;
            }
            if (!PySequence_Check(row.ptr()) || bp::len(row) != cols) return false;
            for (Py_ssize_t j = 0; j < cols; ++j)
                if (!readScalar(row[j], out(i, j))) return false;
        }
        m = out;
        return true;
    }
    static std::string show(const M& v) {
        std::ostringstream s;
        s.precision(6);
        s << "(";
        for (Eigen::Index i = 0; i < v.size(); ++i) s << (i ? ", " : "") << v.data()[i];
        s << ")";
        return s.str();
    }

private:
    template <class S>
    static bool readScalar(const bp::object& o, S& out) {
        if constexpr (std::is_floating_point_v<S>) {
            if (!pyIsReal(o.ptr())) return false;
            out = PyFloat_AsDouble(o.ptr());
        } else {
            if (!pyIsInteger(o.ptr())) return false;
            out = bp::extract<S>(o)();
        }
        return true;
    }
};

// Lists of numbers (e.g. ids), passed to Python as plain lists.
template <class S>
struct Codec<std::vector<S>, std::enable_if_t<std::is_arithmetic_v<S>>> {
    static constexpr const char* expected = "a sequence of numbers";
    static bp::object get(const std::vector<S>& v) {
        bp::list l;
        for (const S& x : v) l.append(x);
        return l;
    }
    static bool set(std::vector<S>& m, const bp::object& o) {
        if (!PySequence_Check(o.ptr()) || PyUnicode_Check(o.ptr())) return false;
        std::vector<S> out(bp::len(o));
        for (std::size_t i = 0; i < out.size(); ++i)
            if (!Codec<S>::set(out[i], o[i])) return false;
        m.swap(out);
        return true;
    }
    static std::string show(const std::vector<S>& v) { return v.empty() ? "[]" : "[...]"; }
};

template <class T>
constexpr bool isEigen = std::is_base_of_v<Eigen::MatrixBase<T>, T>;

// Eigen members are written to archives element by element, under their own name.
template <class Archive, class T>
void archiveMember(Archive& ar, const char* name, T& member) {
    if constexpr (isEigen<T>) {
        auto arr = boost::serialization::make_array(member.data(), member.size());
        ar& boost::serialization::make_nvp(name, arr);
    } else {
        ar& boost::serialization::make_nvp(name, member);
    }
}

// Calls T::hmsphBeforeAccess() if T declares one.
template <class T, class = void>
struct HasBeforeAccess : std::false_type {};
template <class T>
struct HasBeforeAccess<T, std::void_t<decltype(&T::hmsphBeforeAccess)>> : std::true_type {};
template <class T>
void beforeAccess() {
    if constexpr (HasBeforeAccess<T>::value) T::hmsphBeforeAccess();
}

// ---- visitors over the attribute list T::attributes(v) ----
template <class T>
struct SetVisitor {
    T& self;
    const std::string& key;
    const bp::object& value;
    bool found = false;
    template <class C, class M>
    void operator()(M C::*member, const char* name, const char*, unsigned = Default) {
        if (found || key != name) return;
        found = true;
        beforeAccess<T>();
        if (!Codec<M>::set(self.*member, value))
            raise(PyExc_TypeError, std::string(T::hmsphClassName()) + "." + name + ": expected " + Codec<M>::expected +
                                       ", got " + pyTypeName(value));
    }
};

template <class T>
struct DictVisitor {
    const T& self;
    bp::dict& d;
    template <class C, class M>
    void operator()(M C::*member, const char* name, const char*, unsigned = Default) {
        d[name] = Codec<M>::get(self.*member);
    }
};

template <class T, class Archive>
struct ArchiveVisitor {
    T& self;
    Archive& ar;
    template <class C, class M>
    void operator()(M C::*member, const char* name, const char*, unsigned flags = Default) {
        if (flags & NoSave) return;
        archiveMember(ar, name, self.*member);
    }
};

// Calls T::postLoad() if T declares one itself.
template <class T, class = void>
struct HasOwnPostLoad : std::false_type {};
template <class T>
struct HasOwnPostLoad<T, std::void_t<decltype(&T::postLoad)>> : std::is_same<decltype(&T::postLoad), void (T::*)()> {};
template <class T>
void runPostLoad(T& self) {
    if constexpr (HasOwnPostLoad<T>::value) self.postLoad();
}

template <class T>
bool setAttr(T& self, const std::string& key, const bp::object& value) {
    SetVisitor<T> v{self, key, value};
    T::attributes(v);
    return v.found;
}

template <class T>
bp::dict dict(const T& self) {
    beforeAccess<T>();
    bp::dict d;
    DictVisitor<T> v{self, d};
    T::attributes(v);
    return d;
}

template <class T, class Archive>
void serialize(T& self, Archive& ar) {
    using Base = typename T::HmsphBase;
    if constexpr (Archive::is_saving::value) beforeAccess<T>();
    ar& boost::serialization::make_nvp(T::hmsphBaseName(), boost::serialization::base_object<Base>(self));
    ArchiveVisitor<T, Archive> v{self, ar};
    T::attributes(v);
    if constexpr (Archive::is_loading::value) runPostLoad(self);
}

// ---- Python registration ----
// The keyword constructor: Klass(attr=value, ...). Positional arguments are
// refused, unknown keywords raise AttributeError, wrong types TypeError, invalid
// values (checked by postLoad) ValueError; the message names the attribute.
template <class T>
shared_ptr<T>& pendingInstance() {
    thread_local shared_ptr<T> pending;
    return pending;
}
template <class T>
shared_ptr<T> takePendingInstance() {
    return std::move(pendingInstance<T>());
}

template <class T>
bp::object keywordConstructor(bp::tuple args, bp::dict kw) {
    bp::object self = args[0];
    bp::tuple rest(args.slice(1, bp::_));
    shared_ptr<T> instance(new T);
    instance->pyHandleCustomCtorArgs(rest, kw);
    if (bp::len(rest) > 0)
        raise(PyExc_TypeError, std::string(T::hmsphClassName()) + "() takes keyword arguments only (attribute=value)");
    if (bp::len(kw) > 0) instance->pyUpdateAttrs(kw); // sets each, then callPostLoad
    static bp::object install = bp::make_constructor(&takePendingInstance<T>);
    pendingInstance<T>() = instance;
    install(self);
    return bp::object();
}

template <class T, class ClassT>
struct PythonVisitor {
    ClassT& cls;
    const T& defaults;
    template <class C, class M>
    void operator()(M C::*member, const char* name, const char* doc, unsigned flags = Default) {
        std::string fullDoc = std::string(doc) + " (default: " + Codec<M>::show(defaults.*member) + ")";
        bp::object getter;
        if constexpr (isEigen<M>) {
            // by reference, so that s.stress[0,1] = x changes the object (as YADE does)
            auto get = [member](T& obj) -> M& {
                beforeAccess<T>();
                return obj.*member;
            };
            getter = bp::make_function(get, bp::return_internal_reference<>(), boost::mpl::vector<M&, T&>());
        } else {
            auto get = [member](const T& obj) {
                beforeAccess<T>();
                return Codec<M>::get(obj.*member);
            };
            getter = bp::make_function(get, bp::default_call_policies(), boost::mpl::vector<bp::object, const T&>());
        }
        if (flags & ReadOnly) {
            cls.add_property(name, getter, fullDoc.c_str());
            return;
        }
        std::string key(name);
        // Set, then validate (postLoad); a refused value leaves the old one in place.
        auto set = [key, member](T& obj, const bp::object& value) {
            beforeAccess<T>();
            M previous = obj.*member;
            obj.pySetAttr(key, value);
            try {
                obj.callPostLoad();
            } catch (...) {
                obj.*member = previous;
                throw;
            }
        };
        bp::object setter =
            bp::make_function(set, bp::default_call_policies(), boost::mpl::vector<void, T&, const bp::object&>());
        cls.add_property(name, getter, setter, fullDoc.c_str());
    }
};

template <class T, class = void>
struct HasPyExtras : std::false_type {};
template <class T>
struct HasPyExtras<T, std::void_t<decltype(&T::template pyExtras<int>)>> : std::true_type {};

template <class T>
void registerPython(bp::object scope) {
    using Base = typename T::HmsphBase;
    bp::scope inScope(scope);
    bp::docstring_options docOptions(/*user-defined*/ true, /*py signatures*/ false, /*cpp signatures*/ false);
    bp::class_<T, shared_ptr<T>, bp::bases<Base>, boost::noncopyable> cls(T::hmsphClassName(), T::hmsphDoc(),
                                                                          bp::no_init);
    cls.def("__init__", bp::raw_function(&keywordConstructor<T>, 1));
    const T defaults;
    PythonVisitor<T, decltype(cls)> v{cls, defaults};
    T::attributes(v);
    if constexpr (HasPyExtras<T>::value) T::pyExtras(cls);
}

// Index of the base class `depth` levels up, as YADE's dispatchers ask for it.
template <class Base>
const int& baseClassIndex(int depth) {
    static const Base* const base = new Base; // never freed: lives as long as the class
    return depth <= 1 ? base->getClassIndex() : base->getBaseClassIndex(depth - 1);
}

// ---- ClassFactory ----
template <class T>
yade::Factorable* create() {
    return new T;
}
template <class T>
shared_ptr<yade::Factorable> createShared() {
    return shared_ptr<T>(new T);
}
template <class T>
void* createPureCustom() {
    return new T;
}

template <class T>
bool registerClass(const char* file) {
    const char* name = T::hmsphClassName();
    yade::ClassFactory::instance().registerFactorable(name, &create<T>, &createShared<T>, &createPureCustom<T>);
    const char* entry[] = {file, name, nullptr};
    yade::ClassFactory::instance().registerPluginClasses(entry);
    return true;
}

} // namespace reg
} // namespace hmsph

// Declares the YADE identity of Klass (derived from Base) and its Python, attribute
// and archive plumbing; Klass must provide `template <class V> static void attributes(V&)`.
#define HMSPH_CLASS(Klass, Base, Doc)                                                     \
public:                                                                                   \
    using HmsphBase = Base;                                                               \
    static const char* hmsphClassName() {                                                 \
        return #Klass;                                                                    \
    }                                                                                     \
    static const char* hmsphBaseName() {                                                  \
        return #Base;                                                                     \
    }                                                                                     \
    static const char* hmsphDoc() {                                                       \
        return Doc;                                                                       \
    }                                                                                     \
    std::string getClassName() const override {                                           \
        return #Klass;                                                                    \
    }                                                                                     \
    std::string getBaseClassName(unsigned int i = 0) const override {                     \
        return i == 0 ? #Base : "";                                                       \
    }                                                                                     \
    int getBaseClassNumber() const override {                                             \
        return 1;                                                                         \
    }                                                                                     \
    void pySetAttr(const std::string& key, const boost::python::object& value) override { \
        if (!::hmsph::reg::setAttr(*this, key, value)) Base::pySetAttr(key, value);       \
    }                                                                                     \
    boost::python::dict pyDict() const override {                                         \
        boost::python::dict d = ::hmsph::reg::dict(*this);                                \
        d.update(Base::pyDict());                                                         \
        return d;                                                                         \
    }                                                                                     \
    void callPostLoad() override {                                                        \
        Base::callPostLoad();                                                             \
        ::hmsph::reg::runPostLoad(*this);                                                 \
    }                                                                                     \
    void pyRegisterClass(boost::python::object scope) override {                          \
        ::hmsph::reg::registerPython<Klass>(scope);                                       \
    }                                                                                     \
    template <class Archive>                                                              \
    void serialize(Archive& ar, unsigned int) {                                           \
        ::hmsph::reg::serialize(*this, ar);                                               \
    }                                                                                     \
    friend class boost::serialization::access;

// Gives Klass its own dispatch index, below Base in its family.
#define HMSPH_INDEXABLE(Klass, Base)                         \
private:                                                     \
    static int& hmsphClassIndex() {                          \
        static int index = -1;                               \
        return index;                                        \
    }                                                        \
                                                             \
protected:                                                   \
    int& modifyClassIndex() override {                       \
        return hmsphClassIndex();                            \
    }                                                        \
                                                             \
public:                                                      \
    const int& getClassIndex() const override {              \
        return hmsphClassIndex();                            \
    }                                                        \
    const int& getBaseClassIndex(int depth) const override { \
        return ::hmsph::reg::baseClassIndex<Base>(depth);    \
    }

// Registers Klass (in namespace yade) with ClassFactory, yade.wrapper and boost::serialization.
#define HMSPH_REGISTER(Klass)                                                                                 \
    BOOST_CLASS_EXPORT_KEY2(yade::Klass, "yade::" #Klass)                                                     \
    BOOST_CLASS_EXPORT_IMPLEMENT(yade::Klass)                                                                 \
    namespace {                                                                                               \
    [[maybe_unused]] const bool hmsphRegistered_##Klass = ::hmsph::reg::registerClass<yade::Klass>(__FILE__); \
    }
