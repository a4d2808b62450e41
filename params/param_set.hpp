/// The parameter schema shared by the command line, TOML scene files and the Python package.
///
/// One ParamSpec per key (scene key `a_over_R` is flag `--a-over-R`): its type, allowed range and
/// default. A ParamSet holds the resolved values and, for each, where it came from
/// ("fig09.toml:4", "--Fr", "default"), so a bad value is reported at its source. Precedence:
/// default < scene file < --set < explicit flag.
#pragma once
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace vibrocoat::params {

enum class ParamKind { Real, RealOrInf, Integer, Choice, Flag, Text };

struct ParamSpec {
  std::string key;            // scene key, snake_case (flag: '-' for '_', e.g. --a-over-R)
  ParamKind kind = ParamKind::Real;
  std::string default_text;   // parsed like user input; empty: no default (optional key)
  std::string help;
  double lo = -1e300, hi = 1e300;  // allowed range for Real/Integer
  bool lo_open = false, hi_open = false;
  std::vector<std::string> choices;  // for Choice
};

/// A resolved value: double (Real, RealOrInf with +inf), long (Integer), bool (Flag),
/// std::string (Choice, Text).
using ParamValue = std::variant<double, long, bool, std::string>;

class ParamSet {
 public:
  explicit ParamSet(std::vector<ParamSpec> schema);

  /// Parses `text` for `key` and stores it; throws InputError naming `origin`.
  void set_text(const std::string& key, const std::string& text, const std::string& origin);
  void set_value(const std::string& key, ParamValue value, const std::string& origin);

  double real(const std::string& key) const;
  long integer(const std::string& key) const;
  bool flag(const std::string& key) const;
  const std::string& text(const std::string& key) const;
  bool has(const std::string& key) const { return values_.count(key) != 0; }
  const std::string& origin(const std::string& key) const;
  const ParamSpec& spec(const std::string& key) const;
  const std::vector<ParamSpec>& schema() const { return schema_; }
  /// "a_over_R, Fr, mu, ..." for unknown-key messages.
  std::string key_list() const;
  /// Every resolved key = value, for recording in summary.json.
  std::vector<std::pair<std::string, std::string>> as_text() const;

 private:
  std::vector<ParamSpec> schema_;
  std::map<std::string, ParamValue> values_;
  std::map<std::string, std::string> origins_;
};

/// Human-readable allowed range of a spec ("0 < X < 0.5", "one of stick, limit").
std::string allowed_range(const ParamSpec& spec);

/// Flag name of a key: "a_over_R" -> "--a-over-R".
std::string flag_name(const std::string& key);

/// Loads a TOML scene into `params` (every key must be in the schema; tables are not allowed
/// except those named in `ignored_tables`). Throws InputError "file:line: ...".
void load_scene(ParamSet& params, const std::string& path,
                const std::vector<std::string>& ignored_tables = {});

/// Applies "--set KEY=VALUE" overrides.
void apply_overrides(ParamSet& params, const std::vector<std::string>& overrides);

}  // namespace vibrocoat::params
