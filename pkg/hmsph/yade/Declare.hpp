// Shorthands for declaring, without bodies, the virtual functions a YADE class
// overrides; the bodies are in libyade.so. Which class overrides which slot is
// read from abi-facts/vtables.txt.
#pragma once
#include "Core.hpp"

// The Serializable slots nearly every YADE class overrides (vtable slots 2-8, 10, 12).
#define HMSPH_ABI_SERIALIZABLE_SLOTS(Klass)                                              \
    ~Klass() override;                                                                   \
    std::string getBaseClassName(unsigned int = 0) const override;                       \
    int getBaseClassNumber() const override;                                             \
    std::string getClassName() const override;                                           \
    void pySetAttr(const std::string& key, const boost::python::object& value) override; \
    boost::python::dict pyDict() const override;                                         \
    void callPostLoad() override;                                                        \
    void pyRegisterClass(boost::python::object scope) override;

// The Indexable slots of a family's top class (Shape, Material, State, Bound, IGeom,
// IPhys): they open the family's index counter. The order is the vtable's.
#define HMSPH_ABI_INDEX_COUNTER_SLOTS                               \
protected:                                                          \
    int& modifyClassIndex() override;                               \
                                                                    \
public:                                                             \
    const int& getClassIndex() const override;                      \
    const int& getBaseClassIndex(int depth) const override;         \
    const int& getMaxCurrentlyUsedClassIndexOfKin() const override; \
    void incrementMaxCurrentlyUsedClassIndexOfKin() override;

// The Indexable slots a class below the top overrides to carry its own index.
#define HMSPH_ABI_CLASS_INDEX_SLOTS            \
protected:                                     \
    int& modifyClassIndex() override;          \
                                               \
public:                                        \
    const int& getClassIndex() const override; \
    const int& getBaseClassIndex(int depth) const override;
