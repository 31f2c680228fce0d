// hmsph: hand-written declarations of the YADE classes the plugin uses.
//
// Debian 12 ships YADE 2023.02a (yade-double) without headers. Everything in
// pkg/hmsph/yade/ declares, from the measured facts kept in abi-facts/, exactly the
// record layouts and virtual-function orders of the installed libyade.so. Nothing
// here is YADE source text. See README.md in this folder for how each declaration
// is checked.
//
// Conventions of these declarations:
// - A virtual function declared without a body is defined in libyade.so; the
//   compiler then takes the class's vtable and typeinfo from the library as well.
// - Members the plugin never touches are opaque storage of the right size
//   (hmsph::abi::Opaque<N>), keeping their YADE names so the layout test can
//   compare them one by one.
// - Constructors libyade does not export are written here and set the members
//   to YADE's defaults.
#pragma once

#if !defined(EIGEN_DONT_ALIGN) || !defined(EIGEN_DONT_VECTORIZE)
#error \
    "hmsph must be compiled with YADE's Eigen configuration (EIGEN_DONT_ALIGN, EIGEN_DONT_VECTORIZE); see cmake/YadeDefines.cmake"
#endif

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <boost/python.hpp>
#include <boost/shared_ptr.hpp>
#include <boost/enable_shared_from_this.hpp>
#include <cstddef>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace hmsph {
namespace abi {
// Storage standing in for a YADE member the plugin never reads or writes.
template <std::size_t Bytes, std::size_t Align = 8>
struct alignas(Align) Opaque {
    unsigned char bytes[Bytes];
};
} // namespace abi
} // namespace hmsph

// YADE's singleton template lives in the global namespace; instance() is emitted
// by libyade for every singleton it uses.
template <class T>
class Singleton {
protected:
    static T* self;

public:
    static T& instance();
};

namespace yade {

using boost::shared_ptr;
using Real = double;
using Vector2r = Eigen::Matrix<Real, 2, 1>;
using Vector3r = Eigen::Matrix<Real, 3, 1>;
using Vector3i = Eigen::Matrix<int, 3, 1>;
using Matrix3r = Eigen::Matrix<Real, 3, 3>;
using Quaternionr = Eigen::Quaternion<Real>;

// Position and orientation, 56 bytes.
template <class Scalar>
class Se3 {
public:
    Eigen::Matrix<Scalar, 3, 1> position;
    Eigen::Quaternion<Scalar> orientation;
};
using Se3r = Se3<Real>;

class Factorable : public boost::enable_shared_from_this<Factorable> {
public:
    virtual ~Factorable();
    virtual std::string getBaseClassName(unsigned int = 0) const;
    virtual int getBaseClassNumber() const;
    virtual std::string getClassName() const;
};

class Serializable : public Factorable {
public:
    // libyade writes and reads the data of every YADE base class with its own
    // serializer singletons (exported as unique symbols), so this template is never
    // instantiated for real work; hmsph's classes serialize only their own members.
    template <class Archive>
    void serialize(Archive&, unsigned int) {}

    Serializable() = default;
    ~Serializable() override;
    std::string getBaseClassName(unsigned int = 0) const override;
    int getBaseClassNumber() const override;
    std::string getClassName() const override;
    virtual void pySetAttr(const std::string& key, const boost::python::object& value);
    virtual boost::python::dict pyDict() const;
    virtual boost::python::dict pyDictCustom() const;
    virtual void callPostLoad();
    virtual void checkPyClassRegistersItself(const std::string& thisClassName) const;
    virtual void pyRegisterClass(boost::python::object scope);
    virtual void pyHandleCustomCtorArgs(boost::python::tuple& args, boost::python::dict& kw);

    // Sets each key of d through pySetAttr, then calls callPostLoad (libyade).
    void pyUpdateAttrs(const boost::python::dict& d);
};

// Second base of the classes YADE dispatches on (Shape, Material, State, Bound,
// IGeom, IPhys). libyade exports neither its vtable nor its constructor, so its
// virtual functions get bodies here; every real object overrides them all.
class Indexable {
public:
    Indexable() = default;
    virtual void incrementMaxCurrentlyUsedClassIndexOfKin() { notOverridden(); }
    virtual int& modifyClassIndex() {
        notOverridden();
        return unusedIndex();
    }
    virtual ~Indexable() = default;
    virtual const int& getClassIndex() const {
        notOverridden();
        return unusedIndex();
    }
    virtual const int& getBaseClassIndex(int) const {
        notOverridden();
        return unusedIndex();
    }
    virtual const int& getMaxCurrentlyUsedClassIndexOfKin() const {
        notOverridden();
        return unusedIndex();
    }

    // Gives the dynamic class its dispatch index the first time an object of it is
    // built: one past the largest index used so far in its family.
    void createIndex() {
        int& index = modifyClassIndex();
        if (index != -1) return;
        index = getMaxCurrentlyUsedClassIndexOfKin() + 1;
        incrementMaxCurrentlyUsedClassIndexOfKin();
    }

private:
    [[noreturn]] static void notOverridden();
    static int& unusedIndex() {
        static int none = -1;
        return none;
    }
};

} // namespace yade
