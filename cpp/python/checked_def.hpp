// Bindings defined with their arguments converted before the body runs. A
// body declares a numeric parameter as one of the kinds below; def_checked,
// checked (for py::init) and def_with_solver_keywords define it with a
// Python-facing parameter that takes any object, and convert each one by
// convert.hpp's one conversion, naming the argument, before the body runs:
// with the GIL held, so that no value is ever converted after a body releases
// it. (A pybind11 caster alone could not name the argument in its message.)
// Signatures show the kind's Python type (int, float, int | None, ...): the
// tests find every numeric argument there.
#pragma once

#include <pybind11/pybind11.h>

#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "convert.hpp"

namespace swarmc_python {

struct Integer {  // an int within 64 bits
  std::int64_t value;
  static constexpr auto signature = py::detail::const_name("int");
  static Integer from(const char* key, const py::object& v) { return {integer_value(key, v)}; }
};
struct OptionalInteger {  // None or an Integer
  std::optional<std::int64_t> value;
  static constexpr auto signature = py::detail::const_name("int | None");
  static OptionalInteger from(const char* key, const py::object& v) {
    if (v.is_none()) return {std::nullopt};
    return {integer_value(key, v)};
  }
};
struct Real {  // a real number (an int or a float)
  double value;
  static constexpr auto signature = py::detail::const_name("float");
  static Real from(const char* key, const py::object& v) { return {real_value(key, v)}; }
};
struct Threads {  // None (OpenMP's default, 0) or a count in [1, kMaxThreads]
  int value;
  static constexpr auto signature = py::detail::const_name("int | None");
  static Threads from(const char* key, const py::object& v) { return {threads_arg(v, key)}; }
};
struct Integers {  // a sequence of Integer (not a str)
  std::vector<std::int64_t> value;
  static constexpr auto signature = py::detail::const_name("list[int]");
  static Integers from(const char* key, const py::object& v) {
    if (py::isinstance<py::str>(v) || !py::isinstance<py::sequence>(v))
      throw py::type_error(std::string(key) + " = " + shown(v) + ": expected a list of ints");
    Integers out;
    std::size_t k = 0;
    for (const py::handle item : v) {
      const std::string at = std::string(key) + "[" + std::to_string(k++) + "]";
      out.value.push_back(integer_value(at.c_str(), item));
    }
    return out;
  }
};

namespace detail {
template <class T>
struct IsNumeric : std::false_type {};
template <>
struct IsNumeric<Integer> : std::true_type {};
template <>
struct IsNumeric<OptionalInteger> : std::true_type {};
template <>
struct IsNumeric<Real> : std::true_type {};
template <>
struct IsNumeric<Threads> : std::true_type {};
template <>
struct IsNumeric<Integers> : std::true_type {};
template <class T>
constexpr bool is_numeric = IsNumeric<std::decay_t<T>>::value;

// What Python passes for a numeric parameter: the object as given.
template <class Kind>
struct Given {
  py::object value;
};
// A body parameter's type as the defined function takes it.
template <class T>
using Passed = std::conditional_t<is_numeric<T>, Given<std::decay_t<T>>, T>;

template <class T>
decltype(auto) converted(const char* key, Passed<T>&& given) {
  if constexpr (is_numeric<T>)
    return std::decay_t<T>::from(key, given.value);
  else
    return std::forward<Passed<T>>(given);
}

// The names of the py::arg entries among a definition's extras, in order.
inline void arg_names(std::vector<const char*>&) {}
template <class First, class... Rest>
void arg_names(std::vector<const char*>& out, const First& first, const Rest&... rest) {
  if constexpr (std::is_base_of_v<py::arg, First>) out.push_back(first.name);
  arg_names(out, rest...);
}

// Each body parameter's name: the py::args name the last parameters (a
// method's self has none); a numeric parameter without one is a binding bug.
template <class... Own, class... Extra>
std::array<const char*, sizeof...(Own)> parameter_names(const Extra&... extra) {
  std::vector<const char*> names;
  arg_names(names, extra...);
  constexpr std::size_t count = sizeof...(Own);
  if (names.size() > count) throw std::logic_error("checked(): more py::arg entries than parameters");
  const std::size_t offset = count - names.size();
  std::array<const char*, count> out{};
  for (std::size_t k = offset; k < count; ++k) out[k] = names[k - offset];
  constexpr std::array<bool, count> numeric{is_numeric<Own>...};
  for (std::size_t k = 0; k < count; ++k)
    if (numeric[k] && out[k] == nullptr) throw std::logic_error("checked(): a numeric parameter needs a py::arg");
  return out;
}

template <class F>
struct Signature : Signature<decltype(&F::operator())> {};
template <class C, class R, class... Own>
struct Signature<R (C::*)(Own...) const> {
  using Result = R;
  using Params = std::tuple<Own...>;
};

template <class R, class Body, class... Own, std::size_t... K, class... Extra>
auto checked_impl(Body body, std::tuple<Own...>*, std::index_sequence<K...>, const Extra&... extra) {
  const std::array<const char*, sizeof...(Own)> names = parameter_names<Own...>(extra...);
  return [body, names](Passed<Own>... given) -> R {
    // A braced list runs its conversions in order: the first bad argument is the one named.
    return std::apply(body, std::tuple<Own...>{converted<Own>(names[K], std::forward<Passed<Own>>(given))...});
  };
}
}  // namespace detail

// The body (a lambda) as a function whose numeric parameters take any object
// and are converted, named by the extras' py::arg entries, before it runs.
template <class Body, class... Extra>
auto checked(Body body, const Extra&... extra) {
  using S = detail::Signature<Body>;
  using Params = typename S::Params;
  return detail::checked_impl<typename S::Result>(body, static_cast<Params*>(nullptr),
                                                  std::make_index_sequence<std::tuple_size_v<Params>>{}, extra...);
}

// scope.def(name, checked(body, extra...), extra...): a module's function or a class's method.
template <class Scope, class Body, class... Extra>
void def_checked(Scope& scope, const char* name, Body body, const Extra&... extra) {
  scope.def(name, checked(body, extra...), extra...);
}

// cls.def(py::init(checked(body, extra...)), extra...): a constructor from a factory body.
template <class Class, class Body, class... Extra>
void def_init_checked(Class& cls, Body body, const Extra&... extra) {
  cls.def(py::init(checked(body, extra...)), extra...);
}

namespace detail {
// A binding body's own parameters: those after its leading SolverOptions.
template <class F>
struct BodySignature : BodySignature<decltype(&F::operator())> {};
template <class C, class R, class... Own>
struct BodySignature<R (C::*)(swarmc::SolverOptions, Own...) const> {
  using Result = R;
  using Params = std::tuple<Own...>;
};
template <std::size_t>
using KeywordValue = const py::object&;

template <SolverKeywords Which, class R, class Body, class... Own, std::size_t... I, std::size_t... K>
auto with_keyword_values(Body body, std::array<const char*, sizeof...(Own)> names, std::tuple<Own...>*,
                         std::index_sequence<I...>, std::index_sequence<K...>) {
  return [body, names](Passed<Own>... given, KeywordValue<K>... values) -> R {
    // The function's own arguments first, in order, then the keywords (solver_options' order).
    std::tuple<Own...> own{converted<Own>(names[I], std::forward<Passed<Own>>(given))...};
    swarmc::SolverOptions options = solver_options(Which, std::vector<py::object>{values...});
    return std::apply([&](auto&&... o) -> R { return body(std::move(options), std::forward<decltype(o)>(o)...); },
                      std::move(own));
  };
}

template <class... Own, class... OwnArgs>
std::array<const char*, sizeof...(Own)> own_names(std::tuple<Own...>*, const OwnArgs&... own_args) {
  return parameter_names<Own...>(own_args...);
}

template <SolverKeywords Which, class Body, std::size_t... K, class... OwnArgs>
void def_with_keywords(py::module_& m, const char* name, Body body, std::index_sequence<K...> keywords,
                       const OwnArgs&... own_args) {
  using S = BodySignature<Body>;
  using Params = typename S::Params;
  constexpr auto own = std::make_index_sequence<std::tuple_size_v<Params>>{};
  m.def(name,
        with_keyword_values<Which, typename S::Result>(body, own_names(static_cast<Params*>(nullptr), own_args...),
                                                       static_cast<Params*>(nullptr), own, keywords),
        own_args..., solver_keyword_arg(Which, K)...);
}
}  // namespace detail

// m.def(name, ...) of a function taking own_args, then the solver keywords
// `which` lists, with their defaults: body(SolverOptions, own...) gets them
// converted (its own numeric parameters as def_checked's), and help() shows
// every keyword and its default. The body is a lambda whose first parameter
// is the SolverOptions (by value).
template <SolverKeywords Which = SolverKeywords::all, class Body, class... OwnArgs>
void def_with_solver_keywords(py::module_& m, const char* name, Body body, const OwnArgs&... own_args) {
  constexpr std::size_t count = kSolverKeywordCount - (Which == SolverKeywords::all ? 0 : 1);
  detail::def_with_keywords<Which>(m, name, body, std::make_index_sequence<count>{}, own_args...);
}

}  // namespace swarmc_python

namespace pybind11::detail {
// Any object loads (the conversion comes after, with the argument's name); the
// signature shows the kind's Python type.
template <class Kind>
struct type_caster<swarmc_python::detail::Given<Kind>> {
  PYBIND11_TYPE_CASTER(swarmc_python::detail::Given<Kind>, Kind::signature);
  bool load(handle src, bool) {
    value.value = reinterpret_borrow<object>(src);
    return true;
  }
  static handle cast(const swarmc_python::detail::Given<Kind>& given, return_value_policy, handle) {
    return given.value.inc_ref();
  }
};
}  // namespace pybind11::detail
