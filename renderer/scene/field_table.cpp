#include "renderer/scene/field_table.h"

#include <algorithm>
#include <stdexcept>

#include "renderer/core/error.h"
#include "renderer/scene/json_fields.h"

namespace tpps::fields {

using nlohmann::json;
using json_fields::join;

const Field& ObjectSpec::field(std::string_view key) const {
  for (const Field& f : fields)
    if (f.name == key) return f;
  throw std::logic_error("field table '" + name + "' has no field '" + std::string(key) + "'");
}

const std::vector<std::string>* ObjectSpec::case_keys(std::string_view key, std::string_view value) const {
  for (const Case& c : cases)
    if (c.key == key && c.value == value) return &c.keys;
  return nullptr;
}

std::vector<std::string> ObjectSpec::keys() const {
  std::vector<std::string> out;
  for (const Field& f : fields) out.push_back(f.name);
  return out;
}

Field number(std::string name, double lo, double hi, std::string description) {
  Field f;
  f.name = std::move(name), f.type = Type::Number, f.description = std::move(description);
  f.minimum = lo, f.maximum = hi;
  return f;
}

Field integer(std::string name, long long lo, long long hi, std::string description) {
  Field f;
  f.name = std::move(name), f.type = Type::Integer, f.description = std::move(description);
  f.minimum = static_cast<double>(lo), f.maximum = static_cast<double>(hi);
  return f;
}

Field text(std::string name, std::vector<std::string> choices, std::string description) {
  Field f;
  f.name = std::move(name), f.type = Type::String, f.description = std::move(description);
  f.choices = std::move(choices);
  return f;
}

Field vector(std::string name, int size, double lo, double hi, std::string description) {
  Field f;
  f.name = std::move(name), f.type = Type::Vector, f.description = std::move(description);
  f.size = size, f.minimum = lo, f.maximum = hi;
  return f;
}

Field object(std::string name, const ObjectSpec& spec, std::string description) {
  Field f;
  f.name = std::move(name), f.type = Type::Object, f.description = std::move(description);
  f.object = &spec;
  return f;
}

Field array(std::string name, Field item, std::size_t min_items, std::size_t max_items, std::string description) {
  Field f;
  f.name = std::move(name), f.type = Type::Array, f.description = std::move(description);
  f.item = std::make_shared<const Field>(std::move(item));
  f.min_items = min_items, f.max_items = max_items;
  return f;
}

Field map(std::string name, Field value, std::string key_pattern, std::size_t max_items, std::string description) {
  Field f;
  f.name = std::move(name), f.type = Type::Map, f.description = std::move(description);
  f.item = std::make_shared<const Field>(std::move(value));
  f.key_pattern = std::move(key_pattern);
  f.max_items = max_items;
  return f;
}

std::string listed(const std::vector<std::string>& choices) {
  std::string out;
  for (std::size_t i = 0; i < choices.size(); ++i)
    out += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + ("\"" + choices[i] + "\"");
  return out;
}

void check_object(const ObjectSpec& spec, const json& value, const std::string& path) {
  json_fields::require_object(value, path, spec.keys());
  auto has = [&](const std::string& key) { return value.contains(key); };
  for (const std::string& key : spec.required)
    if (!has(key)) throw UserError(join(path, key), "required field is missing");
  for (const auto& [a, b] : spec.exclusive)
    if (has(a) && has(b)) throw UserError(join(path, b), "give either \"" + a + "\" or \"" + b + "\", not both");
  for (const auto& [a, b] : spec.one_of) {
    if (has(a) && has(b)) throw UserError(join(path, b), "give either \"" + a + "\" or \"" + b + "\", not both");
    if (!has(a) && !has(b)) throw UserError(join(path, b), "required field is missing (or give a \"" + a + "\")");
  }
  for (const ObjectSpec::Dependency& d : spec.dependencies) {
    if (!has(d.key)) continue;
    const bool met = has(d.other) && (d.value.empty() || value[d.other] == d.value);
    if (!met)
      throw UserError(join(path, d.key), "only used with \"" + d.other + "\"" +
                                             (d.value.empty() ? "" : ": \"" + d.value + "\"") + d.note);
  }
}

namespace {
const json& at(const json& object, std::string_view key) { return object[std::string(key)]; }
}  // namespace

double read_number(const ObjectSpec& spec, const json& object, const std::string& path, std::string_view key) {
  const Field& f = spec.field(key);
  const std::string where = join(path, key);
  const double x = json_fields::number(at(object, key), where, f.minimum, f.maximum);
  if (f.positive && !(x > 0.0)) throw UserError(where, "expected a number > 0");
  return x;
}

long long read_integer(const ObjectSpec& spec, const json& object, const std::string& path, std::string_view key) {
  const Field& f = spec.field(key);
  const std::string where = join(path, key);
  const long long n = json_fields::integer(at(object, key), where, static_cast<long long>(f.minimum),
                                           static_cast<long long>(f.maximum));
  if (f.int_choices.empty() || std::find(f.int_choices.begin(), f.int_choices.end(), n) != f.int_choices.end()) return n;
  std::vector<std::string> names;
  for (long long c : f.int_choices) names.push_back(std::to_string(c));
  std::string list;
  for (std::size_t i = 0; i < names.size(); ++i) list += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  throw UserError(where, "expected " + list + ", got " + std::to_string(n));
}

glm::dvec3 read_vec3(const ObjectSpec& spec, const json& object, const std::string& path, std::string_view key) {
  const Field& f = spec.field(key);
  return json_fields::vec3(at(object, key), join(path, key), f.minimum, f.maximum);
}

glm::dvec4 read_vec4(const ObjectSpec& spec, const json& object, const std::string& path, std::string_view key) {
  const Field& f = spec.field(key);
  return json_fields::vec4(at(object, key), join(path, key), f.minimum, f.maximum);
}

std::size_t choice_of(const Field& f, const json& value, const std::string& path) {
  const std::string s = json_fields::string(value, path);
  for (std::size_t i = 0; i < f.choices.size(); ++i)
    if (f.choices[i] == s) return i;
  const std::string hint = json_fields::nearest(s, f.choices);
  throw UserError(path, "expected one of " + listed(f.choices) + ", got \"" + s + "\"" +
                            (hint.empty() ? "" : "; did you mean \"" + hint + "\"?"));
}

std::size_t read_choice(const ObjectSpec& spec, const json& object, const std::string& path, std::string_view key) {
  return choice_of(spec.field(key), at(object, key), join(path, key));
}

namespace {
json schema_of(const Field& f, const std::string& ref_prefix) {
  json s;
  switch (f.type) {
    case Type::Number:
      s = {{"type", "number"}, {"maximum", f.maximum}};
      if (f.positive && f.minimum <= 0) s["exclusiveMinimum"] = 0;
      else s["minimum"] = f.minimum;
      break;
    case Type::Integer:
      s = {{"type", "integer"}, {"minimum", static_cast<long long>(f.minimum)}, {"maximum", static_cast<long long>(f.maximum)}};
      if (!f.int_choices.empty()) s["enum"] = f.int_choices;
      break;
    case Type::String:
      s = {{"type", "string"}};
      if (!f.choices.empty()) s["enum"] = f.choices;
      if (f.max_length) s["maxLength"] = f.max_length;
      break;
    case Type::Vector:
      s = {{"type", "array"},
           {"items", {{"type", "number"}, {"minimum", f.minimum}, {"maximum", f.maximum}}},
           {"minItems", f.size},
           {"maxItems", f.size}};
      break;
    case Type::Object: s = {{"$ref", ref_prefix + f.object->name}}; break;
    case Type::Array:
      s = {{"type", "array"}, {"items", schema_of(*f.item, ref_prefix)}};
      if (f.min_items) s["minItems"] = f.min_items;
      if (f.max_items) s["maxItems"] = f.max_items;
      if (f.unique) s["uniqueItems"] = true;
      break;
    case Type::Map:
      s = {{"type", "object"}, {"additionalProperties", schema_of(*f.item, ref_prefix)}};
      if (!f.key_pattern.empty()) s["propertyNames"] = {{"pattern", "^" + f.key_pattern + "$"}};
      if (f.max_items) s["maxProperties"] = f.max_items;
      break;
  }
  if (!f.description.empty()) s["description"] = f.description;
  return s;
}
}  // namespace

json json_schema(const ObjectSpec& spec, const std::string& ref_prefix) {
  json properties = json::object();
  for (const Field& f : spec.fields) properties[f.name] = schema_of(f, ref_prefix);
  json s = {{"type", "object"}, {"properties", properties}, {"additionalProperties", false}};
  if (!spec.description.empty()) s["description"] = spec.description;
  if (!spec.required.empty()) s["required"] = spec.required;
  json all_of = json::array();
  for (const auto& [a, b] : spec.exclusive) all_of.push_back({{"not", {{"required", {a, b}}}}});
  for (const auto& [a, b] : spec.one_of)
    all_of.push_back({{"oneOf", {{{"required", {a}}}, {{"required", {b}}}}}});
  for (const ObjectSpec::Case& c : spec.cases)
    all_of.push_back({{"if", {{"required", {c.key}}, {"properties", {{c.key, {{"const", c.value}}}}}}},
                      {"then", {{"properties", {{c.map, {{"required", c.keys}, {"propertyNames", {{"enum", c.keys}}}}}}}}}});
  if (!all_of.empty()) s["allOf"] = all_of;
  for (const ObjectSpec::Dependency& d : spec.dependencies) {
    json need = {{"required", {d.other}}};
    if (!d.value.empty()) need["properties"] = {{d.other, {{"const", d.value}}}};
    s["dependentSchemas"][d.key] = need;
  }
  return s;
}

}  // namespace tpps::fields
