// The scene loader's own YAML tree (internal to sim/scene): yaml-cpp's document copied into plain
// nodes that remember where each value came from (a line and column of the scene file, or one of
// the --set overrides), so that every error can name its origin. Building the tree also catches
// what yaml-cpp lets through: duplicate keys, keys that are not scalars, several documents, and
// aliases that would expand without bound.
#pragma once

#include <cstdint>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "sim/core/error.h"
#include "sim/core/time.h"

namespace bunnysim::scene_detail {

/// Where a node came from: a 1-based line and column of the scene file, or override number
/// `override_index` (0-based, in command-line order) when it was created by --set.
struct Origin {
  int line = 0;
  int column = 0;
  int override_index = -1;
  [[nodiscard]] bool from_override() const { return override_index >= 0; }

  static Origin at(int line, int column) {
    Origin o;
    o.line = line;
    o.column = column;
    return o;
  }
  static Origin override(int index) {
    Origin o;
    o.override_index = index;
    return o;
  }
};

struct YamlEntry;

/// One node: null, scalar (text as written, `quoted` when it was quoted or tagged `!!str`: a
/// string, never a number or a boolean), sequence or mapping (entries in file order, keys unique).
struct YamlNode {
  enum class Kind { kNull, kScalar, kSequence, kMap };
  Kind kind = Kind::kNull;
  std::string text;
  bool quoted = false;
  bool str_tagged = false;  ///< tagged `!!str` (also `quoted`), for describe_node
  std::vector<YamlNode> items;
  std::vector<YamlEntry> entries;
  Origin origin;

  [[nodiscard]] const YamlEntry* find(std::string_view key) const;
  YamlEntry* find(std::string_view key);
};

/// A key of a mapping with its own origin and its value.
struct YamlEntry {
  std::string key;
  Origin key_origin;
  YamlNode value;
};

/// "a mapping", "a sequence", "nothing (null)", "'abc'", or "the quoted string \"1\"": how a node
/// is named in "expected X, got Y" messages.
std::string describe_node(const YamlNode& node);

/// An ErrorContext naming a file and, when known (> 0), a line and column.
ErrorContext file_context(const std::string& file, int line = 0, int column = 0);

/// Turns errors at an Origin into SimErrors: file, line and column for nodes of the scene file;
/// file "--set" and a message naming the override for nodes an override created.
class ErrorSite {
 public:
  ErrorSite(std::string source_name, std::vector<std::string> overrides)
      : source_name_(std::move(source_name)), overrides_(std::move(overrides)) {}

  [[noreturn]] void fail(const Origin& at, const std::string& message) const;
  [[nodiscard]] const std::string& source_name() const { return source_name_; }
  /// The text of override `index` ("key.path=value").
  [[nodiscard]] const std::string& override_text(int index) const;

 private:
  std::string source_name_;
  std::vector<std::string> overrides_;
};

/// What one YAML document (a scene file, an override's value) may expand to. yaml-cpp shares an
/// anchored node among its aliases, so a few lines can stand for a tree too large to build (nine
/// levels of ten aliases are 10^9 nodes) or an infinite one (an alias inside its own anchor); the
/// document's shape is checked against these before its tree is built (docs/scenes.md, "Limits").
inline constexpr int kMaxYamlDepth = 64;                     ///< sequences and mappings nested
inline constexpr std::int64_t kMaxYamlNodes = 1'000'000;     ///< nodes (keys included), expanded
inline constexpr std::int64_t kMaxYamlAliasNodes = 100'000;  ///< of those, copied by aliases

/// Parses one YAML document into a tree (an empty document gives a null node). Throws SimError
/// for a syntax error (at yaml-cpp's mark), an alias inside its own anchor, a document beyond
/// the limits above, a duplicate key, a key that is not a scalar, or more than one document.
YamlNode parse_yaml_tree(const std::string& text, const std::string& source_name);

/// Applies override `override_index` of `site` ("key.path=value") to `root`: the value is parsed as
/// YAML and replaces or creates the node at the key path; a sequence element is addressed by its
/// index or by the value of its `name` key. Throws SimError (file "--set") for a malformed
/// override (a value that is not YAML or beyond the limits above), a path through a scalar, an
/// index out of range or an unknown element name.
void apply_override(YamlNode& root, const ErrorSite& site, int override_index);

/// Parses a plain YAML number ("10", "-9.80665", "1e-6", "+2", ".5"); nullopt when `text` is
/// not a number. May return an infinity or NaN ("inf", "1e999"); callers check finiteness.
std::optional<double> parse_number(std::string_view text);

/// Formats a double so that parse_number() gives it back exactly: integers below 1e15 in plain
/// digits ("1000000"), anything else in the shortest round-trip form ("0.15", "1e-06").
std::string format_number(double value);

/// Degrees to radians as the loader converts them (value_deg * kRadPerDeg); the writer searches
/// the degree value that converts back to the same double.
inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;

/// physics.step_ms to ticks, rounded to the nearest picosecond (ticks_from_seconds).
Tick step_ticks_from_ms(double step_ms);

/// Edit distance (insertions, deletions, substitutions, adjacent transpositions: optimal string
/// alignment), for "did you mean" suggestions.
int edit_distance(std::string_view a, std::string_view b);

/// " (did you mean 'x'?)" for the closest of `choices` to `word` when it is close, else "".
std::string did_you_mean(std::string_view word, const std::vector<std::string_view>& choices);

}  // namespace bunnysim::scene_detail
