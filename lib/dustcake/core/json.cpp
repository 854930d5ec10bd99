#include "dustcake/core/json.hpp"

#include <cmath>
#include <cstdio>

#include "dustcake/core/error.hpp"

namespace dustcake {

Json& Json::operator[](const std::string& key) {
  if (std::holds_alternative<std::nullptr_t>(m_v)) m_v = Object{};
  auto& obj = std::get<Object>(m_v);
  for (auto& [k, v] : obj)
    if (k == key) return v;
  obj.emplace_back(key, Json{});
  return obj.back().second;
}

void Json::push_back(Json v) {
  if (std::holds_alternative<std::nullptr_t>(m_v)) m_v = Array{};
  std::get<Array>(m_v).push_back(std::move(v));
}

const Json* Json::find(const std::string& key) const {
  if (!is_object()) return nullptr;
  for (const auto& [k, v] : as_object())
    if (k == key) return &v;
  return nullptr;
}

namespace {
void escape(std::string& out, const std::string& s) {
  out += '"';
  for (unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  out += '"';
}
}  // namespace

std::string Json::dump(int indent) const {
  std::string out;
  dump_to(out, indent, 0);
  return out;
}

void Json::dump_to(std::string& out, int indent, int level) const {
  auto newline = [&](int lvl) {
    if (indent < 0) return;
    out += '\n';
    out.append(static_cast<std::size_t>(indent * lvl), ' ');
  };
  if (std::holds_alternative<std::nullptr_t>(m_v)) {
    out += "null";
  } else if (auto b = std::get_if<bool>(&m_v)) {
    out += *b ? "true" : "false";
  } else if (auto d = std::get_if<double>(&m_v)) {
    if (!std::isfinite(*d)) throw Error("JSON output: refusing to write a non-finite number");
    out += format_number(*d);
  } else if (auto u = std::get_if<std::uint64_t>(&m_v)) {
    out += std::to_string(*u);
  } else if (auto s = std::get_if<std::string>(&m_v)) {
    escape(out, *s);
  } else if (auto a = std::get_if<Array>(&m_v)) {
    out += '[';
    for (std::size_t i = 0; i < a->size(); ++i) {
      if (i) out += ',';
      newline(level + 1);
      (*a)[i].dump_to(out, indent, level + 1);
    }
    if (!a->empty()) newline(level);
    out += ']';
  } else if (auto o = std::get_if<Object>(&m_v)) {
    out += '{';
    for (std::size_t i = 0; i < o->size(); ++i) {
      if (i) out += ',';
      newline(level + 1);
      escape(out, (*o)[i].first);
      out += indent < 0 ? ":" : ": ";
      (*o)[i].second.dump_to(out, indent, level + 1);
    }
    if (!o->empty()) newline(level);
    out += '}';
  }
}

}  // namespace dustcake
