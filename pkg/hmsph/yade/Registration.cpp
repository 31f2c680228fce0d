// Out-of-line parts of the registration helper and of the ABI declarations.
#include "Registration.hpp"

namespace yade {

void Indexable::notOverridden() {
    throw std::logic_error("hmsph: an Indexable function was called on an object whose class did not override it");
}

} // namespace yade

namespace hmsph {
namespace reg {

void raise(PyObject* type, const std::string& message) {
    PyErr_SetString(type, message.c_str());
    bp::throw_error_already_set();
    throw std::logic_error(message); // not reached
}

std::string pyTypeName(const bp::object& o) {
    return Py_TYPE(o.ptr())->tp_name;
}

bool pyIsReal(PyObject* o) {
    if (PyFloat_Check(o) || PyLong_Check(o)) return true;
    // numpy scalars and other objects that behave as real numbers, but not strings or complex numbers
    return !PyUnicode_Check(o) && !PyComplex_Check(o) && PyNumber_Check(o) &&
           Py_TYPE(o)->tp_as_number->nb_float != nullptr;
}

bool pyIsInteger(PyObject* o) {
    return PyLong_Check(o) || (!PyFloat_Check(o) && PyIndex_Check(o));
}

} // namespace reg
} // namespace hmsph
