// A report (nlohmann::ordered_json, tools/report_json.h) as Python objects: the dicts, lists,
// ints, floats, strings, booleans and None that json.loads() gives for the CLI's JSON text.
#ifndef QMS_PYTHON_JSON_TO_PYTHON_H
#define QMS_PYTHON_JSON_TO_PYTHON_H

#include <nlohmann/json.hpp>
#include <pybind11/pybind11.h>

#include <stdexcept>

namespace qms_python {

namespace py = pybind11;

inline py::object json_to_python(const nlohmann::ordered_json& j)
{
  typedef nlohmann::ordered_json::value_t T;
  switch(j.type()) {
    case T::null: return py::none();
    case T::boolean: return py::bool_(j.get<bool>());
    case T::number_integer: return py::int_(j.get<std::int64_t>());
    case T::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case T::number_float: return py::float_(j.get<double>());
    case T::string: return py::str(j.get_ref<const std::string&>());
    case T::array: {
      py::list l;
      for(const auto& e : j) l.append(json_to_python(e));
      return std::move(l);
    }
    case T::object: { // (a dict keeps the report's key order)
      py::dict d;
      for(const auto& kv : j.items()) d[py::str(kv.key())] = json_to_python(kv.value());
      return std::move(d);
    }
    default: throw std::logic_error("a report holds a JSON value Python has no type for");
  }
}

} // namespace qms_python

#endif
