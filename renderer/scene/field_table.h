#pragma once
// Field tables: a request object described as data (its keys, each key's type, bounds and
// allowed values, which keys are required or exclusive). The validators (scene_json.cpp,
// image_options.cpp, mesh_export.cpp) read their keys, bounds and choices from these
// tables, and json_schema() turns the same tables into JSON Schema (the OpenAPI document's
// components), so the schema a client is given and the checks the service runs cannot drift.
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <nlohmann/json.hpp>

namespace tpps::fields {

struct ObjectSpec;

enum class Type { Number, Integer, String, Vector, Object, Array, Map };

/// One key of an object (or the items of an array / the values of a map, name "").
struct Field {
  std::string name;
  Type type = Type::Number;
  std::string description;
  double minimum = 0, maximum = 0;     // Number, Integer, Vector elements (inclusive)
  bool positive = false;               // Number: also > 0 (exclusiveMinimum 0)
  std::vector<std::string> choices;    // String: the allowed values (empty: any string)
  std::vector<long long> int_choices;  // Integer: the allowed values (empty: the range)
  int size = 0;                        // Vector: how many numbers
  const ObjectSpec* object = nullptr;  // Object: its table
  std::shared_ptr<const Field> item;   // Array items, Map values
  std::size_t min_items = 0, max_items = 0;  // Array / Map sizes (max 0: unbounded)
  bool unique = false;                 // Array: no value twice
  std::string key_pattern;             // Map: what a key looks like (ECMA regex, anchored)
  std::size_t max_length = 0;          // String: bytes (0: unbounded)
};

/// An object: its keys and the rules between them.
struct ObjectSpec {
  std::string name;         // the schema's name (components/schemas/NAME)
  std::string description;
  std::vector<Field> fields;
  std::vector<std::string> required;
  std::vector<std::pair<std::string, std::string>> exclusive;  // at most one of the two
  std::vector<std::pair<std::string, std::string>> one_of;     // exactly one of the two
  /// {key, other, value, note}: `key` is only used with `other` (equal to `value` if given).
  struct Dependency {
    std::string key, other, value, note;
  };
  std::vector<Dependency> dependencies;
  /// {key, value, map, keys}: when `key` is `value`, the map field `map` holds exactly
  /// `keys` (a preset's point names).
  struct Case {
    std::string key, value, map;
    std::vector<std::string> keys;
  };
  std::vector<Case> cases;
  /// The keys of the case whose `key` is `value` (nullptr when none is).
  const std::vector<std::string>* case_keys(std::string_view key, std::string_view value) const;

  /// The field named `key` (a programming error, std::logic_error, when absent).
  const Field& field(std::string_view key) const;
  /// The field names, in table order.
  std::vector<std::string> keys() const;
};

// Builders for the tables (a short line per field).
Field number(std::string name, double lo, double hi, std::string description);
Field integer(std::string name, long long lo, long long hi, std::string description);
Field text(std::string name, std::vector<std::string> choices, std::string description);
Field vector(std::string name, int size, double lo, double hi, std::string description);
Field object(std::string name, const ObjectSpec& spec, std::string description);
Field array(std::string name, Field item, std::size_t min_items, std::size_t max_items, std::string description);
Field map(std::string name, Field value, std::string key_pattern, std::size_t max_items, std::string description);

/// Checks `value` is an object whose keys are all in `spec` (with a "did you mean"), and
/// the table's rules: required keys present, exclusive pairs not both, one_of pairs exactly
/// one, dependencies met. UserError naming the path otherwise. Values are not read here.
void check_object(const ObjectSpec& spec, const nlohmann::json& value, const std::string& path);

/// The value of `key` in `object` (which holds it), checked against the table's type and
/// bounds; the UserError names `path`.`key`.
double read_number(const ObjectSpec& spec, const nlohmann::json& object, const std::string& path, std::string_view key);
long long read_integer(const ObjectSpec& spec, const nlohmann::json& object, const std::string& path,
                       std::string_view key);
glm::dvec3 read_vec3(const ObjectSpec& spec, const nlohmann::json& object, const std::string& path, std::string_view key);
glm::dvec4 read_vec4(const ObjectSpec& spec, const nlohmann::json& object, const std::string& path, std::string_view key);
/// The index of the value of `key` in the field's choices ("did you mean" otherwise).
std::size_t read_choice(const ObjectSpec& spec, const nlohmann::json& object, const std::string& path,
                        std::string_view key);
/// `value` against a choice field (for array items, whose path is an element's).
std::size_t choice_of(const Field& field, const nlohmann::json& value, const std::string& path);
/// '"a", "b" or "c"': the field's choices for messages.
std::string listed(const std::vector<std::string>& choices);

/// JSON Schema (2020-12) of `spec`; an Object field refers to its table as
/// `ref_prefix` + name (e.g. "#/components/schemas/").
nlohmann::json json_schema(const ObjectSpec& spec, const std::string& ref_prefix);

}  // namespace tpps::fields
