#pragma once
// A small JSON value for the CLI's --json output (write-only, insertion-ordered objects).
// Numbers are printed in shortest round-trip form; NaN/Inf are refused (they are not JSON).
#include <initializer_list>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace dustcake {

class Json {
 public:
  using Array = std::vector<Json>;
  using Object = std::vector<std::pair<std::string, Json>>;

  Json() : m_v(nullptr) {}
  Json(std::nullptr_t) : m_v(nullptr) {}
  Json(bool b) : m_v(b) {}
  Json(double d) : m_v(d) {}
  Json(int i) : m_v(static_cast<double>(i)) {}
  Json(long i) : m_v(static_cast<double>(i)) {}
  Json(long long i) : m_v(static_cast<double>(i)) {}
  /// Unsigned integers are kept exact (seeds up to 2^64 - 1 print as integers, not as doubles).
  Json(unsigned long i) : m_v(static_cast<std::uint64_t>(i)) {}
  Json(unsigned long long i) : m_v(static_cast<std::uint64_t>(i)) {}
  Json(unsigned i) : m_v(static_cast<double>(i)) {}
  Json(const char* s) : m_v(std::string(s)) {}
  Json(std::string s) : m_v(std::move(s)) {}
  Json(Array a) : m_v(std::move(a)) {}
  Json(Object o) : m_v(std::move(o)) {}

  static Json object() { return Json(Object{}); }
  static Json array() { return Json(Array{}); }

  /// Object access: inserts the key (in order) if absent. Turns a null into an object.
  Json& operator[](const std::string& key);
  /// Appends to an array (a null becomes an array).
  void push_back(Json v);

  bool is_object() const { return std::holds_alternative<Object>(m_v); }
  bool is_array() const { return std::holds_alternative<Array>(m_v); }
  bool is_number() const { return std::holds_alternative<double>(m_v) || std::holds_alternative<std::uint64_t>(m_v); }
  double as_number() const {
    if (auto u = std::get_if<std::uint64_t>(&m_v)) return static_cast<double>(*u);
    return std::get<double>(m_v);
  }
  const Object& as_object() const { return std::get<Object>(m_v); }
  const Array& as_array() const { return std::get<Array>(m_v); }
  const Json* find(const std::string& key) const;

  /// Serialises. indent < 0: compact; otherwise pretty with that many spaces.
  std::string dump(int indent = 2) const;

 private:
  void dump_to(std::string& out, int indent, int level) const;
  std::variant<std::nullptr_t, bool, double, std::uint64_t, std::string, Array, Object> m_v;
};

}  // namespace dustcake
