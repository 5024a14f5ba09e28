// Case-file configuration: TOML (toml++) validated against a declared schema.
//
// Every option a command accepts is declared once in a Schema (key, type,
// default, range or choices, one line of documentation). Loading a file checks
// every key against the schema before anything runs: an unknown key, a wrong
// type, a value out of range, a missing required key or a missing file is an
// InputError naming the file, the key and the reason. Command-line overrides
// (`--set section.key=value`) go through the same checks. The same schema
// prints the option reference in docs/ (Schema::markdown).
#pragma once
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace osprey {

enum class OptType { Bool, Int, Real, String, Choice, File, RealList, IntList, StringList };

using OptValue = std::variant<bool, long long, double, std::string, std::vector<double>,
                              std::vector<long long>, std::vector<std::string>>;

struct OptionSpec {
  std::string key;  // dotted: "section.key"
  OptType type = OptType::Real;
  std::string doc;
  std::optional<OptValue> def;  // none: required unless `optional_` is set
  bool optional_no_default = false;
  // Int and IntList: an infinite bound stands for the bound of int (the type
  // the callers store them in); an option read into a wider type declares it.
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  bool max_exclusive = false;
  std::vector<std::string> choices;
  std::string unit;
};

// Fluent declaration handle returned by Schema::add.
class OptionBuilder {
 public:
  explicit OptionBuilder(OptionSpec& s) : s_(s) {}
  OptionBuilder& def(bool v) {
    s_.def = v;
    return *this;
  }
  OptionBuilder& def(int v) { return def_num(static_cast<double>(v)); }
  OptionBuilder& def(long long v) { return def_num(static_cast<double>(v)); }
  OptionBuilder& def(double v) { return def_num(v); }
  OptionBuilder& def(const char* v) {
    s_.def = std::string(v);
    return *this;
  }
  OptionBuilder& def(const std::string& v) {
    s_.def = v;
    return *this;
  }
  OptionBuilder& def(const std::vector<double>& v) {
    s_.def = v;
    return *this;
  }
  OptionBuilder& def(const std::vector<long long>& v) {
    s_.def = v;
    return *this;
  }
  OptionBuilder& def(const std::vector<std::string>& v) {
    s_.def = v;
    return *this;
  }
  // No default and not required: Config::has() tells whether it was given.
  OptionBuilder& optional() {
    s_.optional_no_default = true;
    return *this;
  }
  OptionBuilder& min(double v, bool exclusive = false) {
    s_.min = v;
    s_.min_exclusive = exclusive;
    return *this;
  }
  OptionBuilder& max(double v, bool exclusive = false) {
    s_.max = v;
    s_.max_exclusive = exclusive;
    return *this;
  }
  OptionBuilder& range(double lo, double hi) {
    s_.min = lo;
    s_.max = hi;
    return *this;
  }
  OptionBuilder& positive() { return min(0.0, true); }
  OptionBuilder& unit(const std::string& u) {
    s_.unit = u;
    return *this;
  }

 private:
  OptionBuilder& def_num(double v);
  OptionSpec& s_;
};

// Refuses (InputError "name:line: ...") TOML text whose keys have more than 65
// dotted parts: toml++ 3.3 parses them by recursion and overflows the stack
// (a segfault) at some 60 000. Config::parse calls it; code that hands other
// TOML to toml++ itself should too.
void check_toml_key_depth(const std::string& text, const std::string& name);

class Schema {
 public:
  // Sections are documented once; options belong to the section of their key prefix.
  void section(const std::string& name, const std::string& doc);
  OptionBuilder add(const std::string& key, OptType type, const std::string& doc);
  OptionBuilder choice(const std::string& key, std::vector<std::string> choices,
                       const std::string& doc);
  const OptionSpec* find(const std::string& key) const;
  const std::vector<OptionSpec>& options() const { return opts_; }
  // The option reference as Markdown (one table per section).
  std::string markdown(const std::string& title) const;
  // Closest declared key to `key` (for "did you mean"), empty if none is close.
  std::string suggest(const std::string& key) const;

 private:
  std::vector<OptionSpec> opts_;
  std::vector<std::pair<std::string, std::string>> sections_;
};

// A validated set of option values.
class Config {
 public:
  // Parses `file`, applies `overrides` ("section.key=value", TOML syntax for the
  // value; a bare word is taken as a string) and validates everything.
  static Config load(const Schema& schema, const std::string& file,
                     const std::vector<std::string>& overrides = {});
  // Same from TOML text (tests); `name` stands for the file in messages.
  static Config parse(const Schema& schema, const std::string& toml_text, const std::string& name,
                      const std::vector<std::string>& overrides = {},
                      const std::string& base_dir = ".");

  bool has(const std::string& key) const;  // given in the file or an override
  bool boolean(const std::string& key) const;
  long long integer(const std::string& key) const;
  double real(const std::string& key) const;
  std::string string(const std::string& key) const;  // String, Choice
  std::string file(const std::string& key) const;    // File: path resolved against the case dir
  std::vector<double> reals(const std::string& key) const;
  std::vector<long long> integers(const std::string& key) const;
  std::vector<std::string> strings(const std::string& key) const;

  // The case file, followed by the --set overrides when there are any
  // ("case.toml with --set 'a.b=1' --set 'c.d=2'"): what a check that combines
  // several keys names as the place of the error.
  const std::string& source() const { return source_; }
  // Where one key's value came from: the case file, "--set 'key=value'" or "the default".
  std::string origin(const std::string& key) const;
  // All effective values (given and defaults) as TOML text, for the run record.
  std::string dump() const;

 private:
  const OptValue& value(const std::string& key, OptType expect) const;
  const Schema* schema_ = nullptr;
  std::string source_;
  std::string base_dir_;
  std::map<std::string, OptValue> given_;
  std::map<std::string, std::string> origin_;
};

// How a run's resolved case (Config::dump text, kept with its results) differs
// from the case a command resolves now: keys whose values differ (old, new),
// keys the old text has and this build does not, and keys only this build has,
// split by whether they stand at their defaults (the options a newer build
// added: an earlier build behaved as their defaults do, the rule every new key
// follows) or were given.
struct ResolvedCaseDiff {
  std::vector<std::string> changed;  // "key (old -> new)"
  std::vector<std::string> removed, added_default, added_given;
  // The old run is this case's, written by an earlier build: nothing differs
  // but options added since, at their defaults.
  bool same_but_added_defaults() const {
    return changed.empty() && removed.empty() && added_given.empty();
  }
};
// The "section.key" -> value text entries of a Config::dump text.
std::map<std::string, std::string> dump_entries(const std::string& dump_text);
ResolvedCaseDiff diff_resolved_cases(const std::string& old_dump, const Config& now);

}  // namespace osprey
