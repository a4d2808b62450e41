#include "params/param_set.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "params/input_error.hpp"

namespace vibrocoat::params {
namespace {

std::string format_number(double x) { return fmt::format("{}", x); }

// Meta keys every scene may carry; they are read by `vibrocoat run`, not by the command schema.
bool is_meta_key(const std::string& key) {
  return key == "kind" || key == "title" || key == "description";
}

bool in_range(const ParamSpec& s, double x) {
  const bool lo_ok = s.lo_open ? x > s.lo : x >= s.lo;
  const bool hi_ok = s.hi_open ? x < s.hi : x <= s.hi;
  return lo_ok && hi_ok;
}

}  // namespace

std::string flag_name(const std::string& key) {
  std::string f = key;
  std::replace(f.begin(), f.end(), '_', '-');
  return "--" + f;
}

std::string allowed_range(const ParamSpec& s) {
  switch (s.kind) {
    case ParamKind::Choice: {
      std::string out = "one of ";
      for (size_t i = 0; i < s.choices.size(); ++i) out += (i ? ", " : "") + s.choices[i];
      return out;
    }
    case ParamKind::Flag: return "true or false";
    case ParamKind::Text: return "any text";
    default: break;
  }
  std::string r;
  const bool has_lo = s.lo > -1e299, has_hi = s.hi < 1e299;
  if (has_lo) r += format_number(s.lo) + (s.lo_open ? " < " : " <= ");
  r += "X";
  if (has_hi) r += (s.hi_open ? " < " : " <= ") + format_number(s.hi);
  if (!has_lo && !has_hi) r = "any finite number";
  if (s.kind == ParamKind::Integer) r += " (integer)";
  if (s.kind == ParamKind::RealOrInf) r += ", or inf";
  return r;
}

ParamSet::ParamSet(std::vector<ParamSpec> schema) : schema_(std::move(schema)) {
  for (const auto& s : schema_)
    if (!s.default_text.empty()) set_text(s.key, s.default_text, "default");
}

const ParamSpec& ParamSet::spec(const std::string& key) const {
  for (const auto& s : schema_)
    if (s.key == key) return s;
  throw InputError(fmt::format("unknown key '{}' (allowed: {})", key, key_list()));
}

std::string ParamSet::key_list() const {
  std::string out;
  for (size_t i = 0; i < schema_.size(); ++i) out += (i ? ", " : "") + schema_[i].key;
  return out;
}

void ParamSet::set_value(const std::string& key, ParamValue value, const std::string& origin) {
  const ParamSpec& s = spec(key);
  auto fail = [&](const std::string& shown) {
    throw InputError(fmt::format("{}: key '{}': value '{}' is not allowed (allowed: {})", origin,
                                 key, shown, allowed_range(s)));
  };
  switch (s.kind) {
    case ParamKind::Real:
    case ParamKind::RealOrInf: {
      double x = 0;
      if (auto* d = std::get_if<double>(&value)) x = *d;
      else if (auto* l = std::get_if<long>(&value)) x = static_cast<double>(*l);
      else fail(std::holds_alternative<bool>(value) ? "a boolean" : std::get<std::string>(value));
      if (std::isnan(x)) fail("nan");
      if (std::isinf(x) && !(s.kind == ParamKind::RealOrInf && x > 0)) fail(format_number(x));
      if (std::isfinite(x) && !in_range(s, x)) fail(format_number(x));
      value = x;
      break;
    }
    case ParamKind::Integer: {
      auto* l = std::get_if<long>(&value);
      if (!l) {
        auto* d = std::get_if<double>(&value);
        if (d && std::floor(*d) == *d && std::fabs(*d) < 9e15) value = static_cast<long>(*d);
        else fail(d ? format_number(*d) : "a non-integer");
      }
      if (!in_range(s, static_cast<double>(std::get<long>(value))))
        fail(std::to_string(std::get<long>(value)));
      break;
    }
    case ParamKind::Flag:
      if (!std::holds_alternative<bool>(value)) fail("a non-boolean");
      break;
    case ParamKind::Choice: {
      auto* t = std::get_if<std::string>(&value);
      if (!t) fail("a non-string");
      if (std::find(s.choices.begin(), s.choices.end(), *t) == s.choices.end()) fail(*t);
      break;
    }
    case ParamKind::Text:
      if (!std::holds_alternative<std::string>(value)) fail("a non-string");
      break;
  }
  values_[key] = std::move(value);
  origins_[key] = origin;
}

void ParamSet::set_text(const std::string& key, const std::string& text,
                        const std::string& origin) {
  const ParamSpec& s = spec(key);
  switch (s.kind) {
    case ParamKind::Real:
    case ParamKind::RealOrInf:
    case ParamKind::Integer: {
      if (text == "inf" || text == "+inf" || text == "Inf") {
        set_value(key, HUGE_VAL, origin);
        return;
      }
      const char* begin = text.c_str();
      char* end = nullptr;
      errno = 0;
      const double x = std::strtod(begin, &end);
      if (end == begin || *end != '\0' || errno == ERANGE)
        throw InputError(fmt::format("{}: key '{}': '{}' is not a number (allowed: {})", origin,
                                     key, text, allowed_range(s)));
      set_value(key, x, origin);
      return;
    }
    case ParamKind::Flag:
      if (text == "true" || text == "1" || text.empty()) set_value(key, true, origin);
      else if (text == "false" || text == "0") set_value(key, false, origin);
      else set_value(key, text, origin);
      return;
    default: set_value(key, text, origin);
  }
}

double ParamSet::real(const std::string& key) const { return std::get<double>(values_.at(key)); }
long ParamSet::integer(const std::string& key) const { return std::get<long>(values_.at(key)); }
bool ParamSet::flag(const std::string& key) const {
  auto it = values_.find(key);
  return it != values_.end() && std::get<bool>(it->second);
}
const std::string& ParamSet::text(const std::string& key) const {
  return std::get<std::string>(values_.at(key));
}
const std::string& ParamSet::origin(const std::string& key) const { return origins_.at(key); }

std::vector<std::pair<std::string, std::string>> ParamSet::as_text() const {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& s : schema_) {
    auto it = values_.find(s.key);
    if (it == values_.end()) continue;
    std::string t = std::visit(
        [](const auto& v) -> std::string {
          using V = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<V, std::string>) return v;
          else if constexpr (std::is_same_v<V, bool>) return v ? "true" : "false";
          else if constexpr (std::is_same_v<V, double>) return std::isinf(v) ? "inf" : fmt::format("{}", v);
          else return std::to_string(v);
        },
        it->second);
    out.emplace_back(s.key, t);
  }
  return out;
}

void apply_overrides(ParamSet& params, const std::vector<std::string>& overrides) {
  for (const auto& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos)
      throw InputError(fmt::format("--set '{}': expected KEY=VALUE", o));
    std::string value = o.substr(eq + 1);
    if (value.size() >= 2 && value.front() == '"' && value.back() == '"')
      value = value.substr(1, value.size() - 2);
    params.set_text(o.substr(0, eq), value, "--set " + o.substr(0, eq));
  }
}

void load_scene(ParamSet& params, const std::string& path,
                const std::vector<std::string>& ignored_tables) {
  toml::table table;
  try {
    table = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    const auto& where = e.source().begin;
    if (where.line == 0)
      throw InputError(fmt::format("{}: cannot read scene file: {}", path, e.description()));
    throw InputError(fmt::format("{}:{}: TOML syntax error: {}", path, where.line, e.description()));
  }
  for (const auto& [k, node] : table) {
    const std::string key(k.str());
    const std::string origin = fmt::format("{}:{}", path, node.source().begin.line);
    if (is_meta_key(key)) continue;
    if (node.is_table()) {
      if (std::find(ignored_tables.begin(), ignored_tables.end(), key) != ignored_tables.end())
        continue;
      throw InputError(fmt::format("{}: unknown table [{}]", origin, key));
    }
    if (!params.has(key)) {
      bool known = false;
      for (const auto& s : params.schema()) known = known || s.key == key;
      if (!known)
        throw InputError(fmt::format("{}: unknown key '{}' (allowed: {})", origin, key,
                                     params.key_list()));
    }
    if (const toml::array* arr = node.as_array()) {
      // A list (of numbers or strings) for a Text key: stored comma-separated.
      if (params.spec(key).kind != ParamKind::Text)
        throw InputError(fmt::format("{}: key '{}': wrong type: a list where a single value is "
                                     "expected (allowed: {})", origin, key, allowed_range(params.spec(key))));
      std::string joined;
      for (const auto& item : *arr) {
        std::string text;
        if (auto d = item.value<double>()) text = fmt::format("{}", *d);
        else if (auto t = item.value<std::string>()) text = *t;
        else throw InputError(fmt::format("{}: key '{}': list items must be numbers or strings", origin, key));
        joined += (joined.empty() ? "" : ",") + text;
      }
      params.set_value(key, joined, origin);
    } else if (auto v = node.value_exact<double>()) params.set_value(key, *v, origin);
    else if (auto i = node.value_exact<int64_t>()) params.set_value(key, static_cast<long>(*i), origin);
    else if (auto b = node.value_exact<bool>()) params.set_value(key, *b, origin);
    else if (auto s = node.value_exact<std::string>()) {
      const ParamSpec& spec = params.spec(key);
      if (spec.kind == ParamKind::Real || spec.kind == ParamKind::RealOrInf ||
          spec.kind == ParamKind::Integer) {
        if (*s != "inf")
          throw InputError(fmt::format("{}: key '{}': wrong type: string \"{}\" where a number is "
                                       "expected (allowed: {})", origin, key, *s, allowed_range(spec)));
        params.set_text(key, *s, origin);
      } else {
        params.set_value(key, *s, origin);
      }
    } else {
      throw InputError(fmt::format("{}: key '{}': unsupported value type (allowed: {})", origin,
                                   key, allowed_range(params.spec(key))));
    }
  }
}

}  // namespace vibrocoat::params
