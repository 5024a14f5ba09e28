#include "config.hpp"

#include <toml++/toml.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "error.hpp"

namespace osprey {
namespace {

const char* type_name(OptType t) {
  switch (t) {
    case OptType::Bool:
      return "boolean";
    case OptType::Int:
      return "integer";
    case OptType::Real:
      return "number";
    case OptType::String:
      return "string";
    case OptType::Choice:
      return "choice";
    case OptType::File:
      return "file";
    case OptType::RealList:
      return "list of numbers";
    case OptType::IntList:
      return "list of integers";
    case OptType::StringList:
      return "list of strings";
  }
  return "?";
}

std::string fmt_num(double v) {
  std::ostringstream os;
  os.precision(12);
  os << v;
  return os.str();
}

// The shortest text that reads back as the same double, kept a TOML float
// ("100.0", "-0.0"): the run record must reproduce the run.
std::string exact_num(double v) {
  char b[40];
  for (int prec = 15; prec <= 17; ++prec) {
    std::snprintf(b, sizeof b, "%.*g", prec, v);
    if (std::strtod(b, nullptr) == v) break;
  }
  std::string r = b;
  if (r.find_first_of(".eEn") == std::string::npos) r += ".0";
  return r;
}

// A TOML basic string: quotes, backslashes and control characters escaped
// (TOML allows none of them raw), so that dump() reads back.
std::string quoted(const std::string& s) {
  std::string r = "\"";
  for (char ch : s) {
    const unsigned char u = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') {
      r += '\\';
      r += ch;
    } else if (ch == '\n') {
      r += "\\n";
    } else if (ch == '\t') {
      r += "\\t";
    } else if (u < 0x20 || u == 0x7f) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04X", u);
      r += b;
    } else {
      r += ch;
    }
  }
  return r + "\"";
}

// Whether `s` is UTF-8 (TOML text must be): no stray continuation bytes,
// overlong forms, surrogates or code points past U+10FFFF.
bool valid_utf8(const std::string& s) {
  for (size_t k = 0; k < s.size();) {
    const unsigned char c = static_cast<unsigned char>(s[k]);
    const int n = c < 0x80                ? 0
                  : c >= 0xc2 && c < 0xe0 ? 1
                  : c >= 0xe0 && c < 0xf0 ? 2
                  : c >= 0xf0 && c < 0xf5 ? 3
                                          : -1;
    if (n < 0 || k + n >= s.size()) return false;
    unsigned cp = n == 0 ? c : c & (0x3f >> n);
    for (int j = 1; j <= n; ++j) {
      const unsigned char d = static_cast<unsigned char>(s[k + j]);
      if ((d & 0xc0) != 0x80) return false;
      cp = cp << 6 | (d & 0x3f);
    }
    if ((n == 2 && (cp < 0x800 || (cp >= 0xd800 && cp < 0xe000))) ||
        (n == 3 && (cp < 0x10000 || cp > 0x10ffff)))
      return false;
    k += n + 1;
  }
  return true;
}

// TOML text of a value; `exact`: numbers that read back bit for bit (the run
// record), else 12 digits (the option reference).
std::string value_text(const OptValue& v, bool exact) {
  struct V {
    bool exact;
    std::string num(double d) const { return exact ? exact_num(d) : fmt_num(d); }
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(long long i) const { return std::to_string(i); }
    std::string operator()(double d) const { return num(d); }
    std::string operator()(const std::string& s) const { return quoted(s); }
    std::string operator()(const std::vector<double>& l) const {
      std::string r = "[";
      for (size_t k = 0; k < l.size(); ++k) r += (k ? ", " : "") + num(l[k]);
      return r + "]";
    }
    std::string operator()(const std::vector<long long>& l) const {
      std::string r = "[";
      for (size_t k = 0; k < l.size(); ++k) r += (k ? ", " : "") + std::to_string(l[k]);
      return r + "]";
    }
    std::string operator()(const std::vector<std::string>& l) const {
      std::string r = "[";
      for (size_t k = 0; k < l.size(); ++k) r += (k ? ", " : "") + quoted(l[k]);
      return r + "]";
    }
  };
  return std::visit(V{exact}, v);
}

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> d(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) d[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t prev = d[0];
    d[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      size_t cur = d[j];
      d[j] = std::min({d[j] + 1, d[j - 1] + 1, prev + (a[i - 1] == b[j - 1] ? 0 : 1)});
      prev = cur;
    }
  }
  return d[b.size()];
}

// How messages name a command-line override: the argument as given.
std::string set_arg(const std::string& o) {
  return "--set '" + o + "'";
}

[[noreturn]] void fail(const std::string& src, const std::string& key, const std::string& why) {
  throw InputError(src + ": key '" + key + "': " + why);
}

std::string range_text(const OptionSpec& s, double lo, double hi) {
  return std::string(s.min_exclusive ? "(" : "[") + fmt_num(lo) + ", " + fmt_num(hi) +
         (s.max_exclusive ? ")" : "]");
}

void check_range(const std::string& src, const OptionSpec& s, double v) {
  bool lo_bad = s.min_exclusive ? !(v > s.min) : !(v >= s.min);
  bool hi_bad = s.max_exclusive ? !(v < s.max) : !(v <= s.max);
  if (!std::isfinite(v)) fail(src, s.key, "value " + fmt_num(v) + " is not a finite number");
  if (lo_bad || hi_bad)
    fail(src, s.key,
         "value " + fmt_num(v) + " is outside the allowed range " + range_text(s, s.min, s.max));
}

// Integers are checked as the int64 TOML gives: through a double, values past
// 2^53 would round (onto a bound) and converting back past 2^63 is undefined.
// Callers keep most integer options in an int, so an open side of the declared
// range is the range of int: a value that would wrap is refused here instead of
// reaching a later check wrapped; an option read into a wider type declares its range.
long long checked_integer(const std::string& src, const OptionSpec& s, long long v) {
  // hipcc compiles every translation unit for the device as well, where long
  // double is a 64-bit double; this host function never runs there, so the
  // assertion holds only for the host pass that generates the code used.
#if !defined(__HIP_DEVICE_COMPILE__)
  static_assert(std::numeric_limits<long double>::digits >= 64, "long double holds any int64");
#endif
  const double lo = std::isfinite(s.min) ? s.min : std::numeric_limits<int>::min();
  const double hi = std::isfinite(s.max) ? s.max : std::numeric_limits<int>::max();
  const long double x = v;
  const bool lo_bad = s.min_exclusive ? !(x > lo) : !(x >= lo);
  const bool hi_bad = s.max_exclusive ? !(x < hi) : !(x <= hi);
  if (lo_bad || hi_bad)
    fail(src, s.key,
         "value " + std::to_string(v) + " is outside the allowed range " + range_text(s, lo, hi));
  return v;
}

// Converts one TOML node to the option's type, or throws naming the key.
OptValue convert(const std::string& src, const OptionSpec& s, const toml::node& n) {
  auto wrong = [&]() -> OptValue {
    fail(src, s.key, std::string("expected a ") + type_name(s.type));
  };
  auto as_num = [&](const toml::node& x) -> std::optional<double> {
    if (auto i = x.as_integer()) return static_cast<double>(i->get());
    if (auto f = x.as_floating_point()) return f->get();
    return std::nullopt;
  };
  switch (s.type) {
    case OptType::Bool:
      if (auto b = n.as_boolean()) return b->get();
      return wrong();
    case OptType::Int: {
      auto i = n.as_integer();
      if (!i) return wrong();
      return checked_integer(src, s, i->get());
    }
    case OptType::Real: {
      auto v = as_num(n);
      if (!v) return wrong();
      check_range(src, s, *v);
      return *v;
    }
    case OptType::String:
    case OptType::File:
      if (auto str = n.as_string()) return str->get();
      return wrong();
    case OptType::Choice: {
      auto str = n.as_string();
      if (!str) return wrong();
      if (std::find(s.choices.begin(), s.choices.end(), str->get()) == s.choices.end()) {
        std::string list;
        for (auto& c : s.choices) list += (list.empty() ? "" : ", ") + c;
        fail(src, s.key, "'" + str->get() + "' is not one of: " + list);
      }
      return str->get();
    }
    case OptType::RealList: {
      auto arr = n.as_array();
      if (!arr) return wrong();
      std::vector<double> r;
      for (auto& e : *arr) {
        auto v = as_num(e);
        if (!v) return wrong();
        check_range(src, s, *v);
        r.push_back(*v);
      }
      return r;
    }
    case OptType::IntList: {
      auto arr = n.as_array();
      if (!arr) return wrong();
      std::vector<long long> r;
      for (auto& e : *arr) {
        auto i = e.as_integer();
        if (!i) return wrong();
        r.push_back(checked_integer(src, s, i->get()));
      }
      return r;
    }
    case OptType::StringList: {
      auto arr = n.as_array();
      if (!arr) return wrong();
      std::vector<std::string> r;
      for (auto& e : *arr) {
        auto str = e.as_string();
        if (!str) return wrong();
        r.push_back(str->get());
      }
      return r;
    }
  }
  return wrong();
}

// toml++ 3.3 parses a dotted key (a.b.c = 1, [a.b.c], {a.b.c = 1}) by
// recursion, one level per part: some 60 000 parts (a 120 KB line) overflow
// the stack. Osprey's keys have two parts; a line whose keys have more than
// kMaxKeyDots dots is refused before toml++ sees it. The scan skips comments
// and strings and leaves the one decimal point of a number (1.5, 07:32:00.5);
// a line is enough, since TOML keys and inline tables do not span lines.
constexpr int kMaxKeyDots = 64;

}  // namespace

void check_toml_key_depth(const std::string& text, const std::string& name) {
  auto digit = [](char c) { return c >= '0' && c <= '9'; };
  int line = 1, dots = 0, token_dots = 0;
  char token_first = 0;
  for (size_t k = 0; k < text.size(); ++k) {
    const char c = text[k];
    if (c == '\n') {
      ++line, dots = 0, token_dots = 0, token_first = 0;
    } else if (c == '#') {
      while (k + 1 < text.size() && text[k + 1] != '\n') ++k;
    } else if (c == '"' || c == '\'') {
      const bool multi = text.compare(k, 3, std::string(3, c)) == 0;
      k += multi ? 3 : 1;
      for (; k < text.size(); ++k) {
        if (c == '"' && text[k] == '\\') {
          if (++k < text.size() && text[k] == '\n') ++line;  // an escaped character
        } else if (text[k] == '\n') {
          ++line;
          if (!multi) break;  // unterminated: toml++ reports it
        } else if (text[k] == c && (!multi || text.compare(k, 3, std::string(3, c)) == 0)) {
          if (multi) k += 2;
          break;
        }
      }
      token_first = c;
    } else if (c == ' ' || c == '\t' || c == ',' || c == '=' || c == '[' || c == ']' || c == '{' ||
               c == '}') {
      token_dots = 0, token_first = 0;
    } else {
      if (!token_first) token_first = c;
      if (c == '.') {
        const bool decimal = token_dots == 0 && k > 0 && digit(text[k - 1]) &&
                             k + 1 < text.size() && digit(text[k + 1]) &&
                             (digit(token_first) || token_first == '+' || token_first == '-');
        ++token_dots;
        if (!decimal && ++dots > kMaxKeyDots)
          throw InputError(name + ":" + std::to_string(line) + ": keys of more than " +
                           std::to_string(kMaxKeyDots + 1) +
                           " dotted parts (Osprey's keys have two: section.key)");
      }
    }
  }
}

namespace {

// Flattens a TOML table to dotted keys; sub-tables become prefixes.
void flatten(const toml::table& t, const std::string& prefix,
             std::vector<std::pair<std::string, const toml::node*>>& out) {
  for (auto&& [k, v] : t) {
    std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (auto sub = v.as_table())
      flatten(*sub, key, out);
    else
      out.emplace_back(key, &v);
  }
}

}  // namespace

OptionBuilder& OptionBuilder::def_num(double v) {
  if (s_.type == OptType::Int)
    s_.def = static_cast<long long>(v);
  else
    s_.def = v;
  return *this;
}

void Schema::section(const std::string& name, const std::string& doc) {
  sections_.emplace_back(name, doc);
}

OptionBuilder Schema::add(const std::string& key, OptType type, const std::string& doc) {
  if (find(key)) throw std::logic_error("option declared twice: " + key);
  opts_.push_back(OptionSpec{});
  opts_.back().key = key;
  opts_.back().type = type;
  opts_.back().doc = doc;
  return OptionBuilder(opts_.back());
}

OptionBuilder Schema::choice(const std::string& key, std::vector<std::string> choices,
                             const std::string& doc) {
  auto b = add(key, OptType::Choice, doc);
  opts_.back().choices = std::move(choices);
  return b;
}

const OptionSpec* Schema::find(const std::string& key) const {
  for (auto& o : opts_)
    if (o.key == key) return &o;
  return nullptr;
}

std::string Schema::suggest(const std::string& key) const {
  std::string best;
  size_t bd = std::max<size_t>(3, key.size() / 3) + 1;
  for (auto& o : opts_) {
    size_t d = edit_distance(key, o.key);
    if (d < bd) bd = d, best = o.key;
  }
  return best;
}

std::string Schema::markdown(const std::string& title) const {
  std::ostringstream md;
  md << "# " << title << "\n\n"
     << "Generated by `osprey options --markdown`; do not edit by hand (a test compares it with "
        "the schema).\nKeys are `section.key` in the case file (TOML tables) and in `--set "
        "section.key=value`.\n";
  std::vector<std::string> names;
  for (auto& o : opts_) {
    std::string sec = o.key.substr(0, o.key.find('.'));
    if (std::find(names.begin(), names.end(), sec) == names.end()) names.push_back(sec);
  }
  for (auto& sec : names) {
    md << "\n## [" << sec << "]\n\n";
    for (auto& s : sections_)
      if (s.first == sec) md << s.second << "\n\n";
    md << "| key | type | default | allowed | description |\n|---|---|---|---|---|\n";
    for (auto& o : opts_) {
      if (o.key.substr(0, o.key.find('.')) != sec) continue;
      std::string allowed;
      if (o.type == OptType::Choice) {
        for (auto& c : o.choices) allowed += (allowed.empty() ? "" : ", ") + ("`" + c + "`");
      } else if (std::isfinite(o.min) || std::isfinite(o.max)) {
        allowed = std::string(o.min_exclusive ? "(" : "[") +
                  (std::isfinite(o.min) ? fmt_num(o.min) : "-inf") + ", " +
                  (std::isfinite(o.max) ? fmt_num(o.max) : "inf") + (o.max_exclusive ? ")" : "]");
      }
      std::string d = o.def ? "`" + value_text(*o.def, false) + "`"
                            : (o.optional_no_default ? "(unset)" : "**required**");
      std::string doc = o.doc + (o.unit.empty() ? "" : " [" + o.unit + "]");
      md << "| `" << o.key.substr(o.key.find('.') + 1) << "` | " << type_name(o.type) << " | " << d
         << " | " << allowed << " | " << doc << " |\n";
    }
  }
  return md.str();
}

Config Config::load(const Schema& schema, const std::string& file,
                    const std::vector<std::string>& overrides) {
  std::error_code ec;
  // A folder opens as an empty stream; it would be reported as missing keys.
  if (std::filesystem::is_directory(file, ec))
    throw InputError(file + ": is a folder, not a case file");
  std::ifstream in(file);
  if (!in) throw InputError(file + ": cannot open case file");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string dir = std::filesystem::path(file).parent_path().string();
  return parse(schema, ss.str(), file, overrides, dir.empty() ? "." : dir);
}

Config Config::parse(const Schema& schema, const std::string& text, const std::string& name,
                     const std::vector<std::string>& overrides, const std::string& base_dir) {
  Config c;
  c.schema_ = &schema;
  c.source_ = name;
  c.base_dir_ = base_dir;
  // Checks that combine keys blame source(); with overrides they may be the
  // culprits, so source() names them too (origin() tells each key's).
  for (size_t k = 0; k < overrides.size(); ++k)
    c.source_ += (k == 0 ? " with " : " ") + set_arg(overrides[k]);
  check_toml_key_depth(text, name);
  toml::table tbl;
  try {
    tbl = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << name << ":" << e.source().begin.line << ":" << e.source().begin.column << ": "
       << e.description();
    throw InputError(os.str());
  }
  std::vector<std::pair<std::string, const toml::node*>> flat;
  flatten(tbl, "", flat);
  auto take = [&](const std::string& src, const std::string& key, const toml::node& n) {
    const OptionSpec* s = schema.find(key);
    if (!s) {
      std::string hint = schema.suggest(key);
      fail(src, key,
           "unknown key" + (hint.empty() ? std::string() : " (did you mean '" + hint + "'?)"));
    }
    OptValue v = convert(src, *s, n);
    if (s->type == OptType::File) {
      namespace fs = std::filesystem;
      fs::path p(std::get<std::string>(v));
      if (p.empty()) fail(src, key, "empty file name");
      if (p.is_relative()) p = fs::path(base_dir) / p;
      // The error_code form: a name too long or a folder without search
      // permission is a missing file to the user, not a filesystem_error.
      std::error_code ec;
      if (!fs::exists(p, ec)) fail(src, key, "file not found: " + p.string());
      v = p.lexically_normal().string();
    }
    c.given_[key] = v;
    c.origin_[key] = src;
  };
  for (auto& [k, n] : flat) take(name, k, *n);
  for (auto& o : overrides) {
    auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError(set_arg(o) + ": expected section.key=value");
    std::string key = o.substr(0, eq), val = o.substr(eq + 1);
    check_toml_key_depth(val, set_arg(o));
    toml::table t;
    try {
      t = toml::parse("v = " + val);
    } catch (const toml::parse_error&) {
      // A bare word is a string; TOML strings are UTF-8 (else dump() would not read back).
      if (!valid_utf8(val)) throw InputError(set_arg(o) + ": the value is not UTF-8 text");
      t = toml::table{{"v", val}};
    }
    // "1\nx = 2" parses as two keys: the rest would be dropped without a word.
    if (t.size() != 1) throw InputError(set_arg(o) + ": the value is not one TOML value");
    // Overrides of File options are relative to the working directory (base_dir
    // joined to an absolute path leaves it as it is).
    const OptionSpec* s = schema.find(key);
    if (s && s->type == OptType::File) {
      auto str = t["v"].as_string();
      if (str && !str->get().empty()) {
        std::error_code ec;
        auto p = std::filesystem::absolute(str->get(), ec);
        if (ec) throw InputError(set_arg(o) + ": " + ec.message());
        t = toml::table{{"v", p.lexically_normal().string()}};
      }
    }
    take(set_arg(o), key, *t.get("v"));
  }
  for (auto& s : schema.options())
    if (!s.def && !s.optional_no_default && !c.given_.count(s.key))
      fail(name, s.key, "required key is missing");
  return c;
}

bool Config::has(const std::string& key) const {
  return given_.count(key) > 0;
}

std::string Config::origin(const std::string& key) const {
  auto it = origin_.find(key);
  return it != origin_.end() ? it->second : "the default";
}

const OptValue& Config::value(const std::string& key, OptType expect) const {
  const OptionSpec* s = schema_->find(key);
  if (!s) throw std::logic_error("option not declared: " + key);
  bool ok = s->type == expect || (expect == OptType::String && s->type == OptType::Choice);
  if (!ok) throw std::logic_error(std::string("option ") + key + " read as " + type_name(expect));
  auto it = given_.find(key);
  if (it != given_.end()) return it->second;
  if (!s->def) throw InputError(source_ + ": key '" + key + "' is not set and has no default");
  return *s->def;
}

bool Config::boolean(const std::string& k) const {
  return std::get<bool>(value(k, OptType::Bool));
}
long long Config::integer(const std::string& k) const {
  return std::get<long long>(value(k, OptType::Int));
}
double Config::real(const std::string& k) const {
  return std::get<double>(value(k, OptType::Real));
}
std::string Config::string(const std::string& k) const {
  return std::get<std::string>(value(k, OptType::String));
}
std::string Config::file(const std::string& k) const {
  return std::get<std::string>(value(k, OptType::File));
}
std::vector<double> Config::reals(const std::string& k) const {
  return std::get<std::vector<double>>(value(k, OptType::RealList));
}
std::vector<long long> Config::integers(const std::string& k) const {
  return std::get<std::vector<long long>>(value(k, OptType::IntList));
}
std::vector<std::string> Config::strings(const std::string& k) const {
  return std::get<std::vector<std::string>>(value(k, OptType::StringList));
}

std::string Config::dump() const {
  // One table per section, in the order sections first appear: modules declare
  // keys of one section in several places (the [numerics] keys of the viscous
  // options), and TOML refuses a table opened twice.
  auto section = [](const std::string& key) { return key.substr(0, key.rfind('.')); };
  std::vector<std::string> sections;
  for (auto& s : schema_->options())
    if (std::find(sections.begin(), sections.end(), section(s.key)) == sections.end())
      sections.push_back(section(s.key));
  std::ostringstream os;
  for (auto& sec : sections) {
    bool open = false;
    for (auto& s : schema_->options()) {
      if (section(s.key) != sec) continue;
      auto it = given_.find(s.key);
      const OptValue* v = it != given_.end() ? &it->second : (s.def ? &*s.def : nullptr);
      if (!v) continue;
      if (!open) os << (os.tellp() > 0 ? "\n" : "") << "[" << sec << "]\n", open = true;
      os << s.key.substr(s.key.rfind('.') + 1) << " = " << value_text(*v, true) << "\n";
    }
  }
  return os.str();
}

std::map<std::string, std::string> dump_entries(const std::string& dump_text) {
  std::map<std::string, std::string> out;
  std::istringstream is(dump_text);
  std::string line, section;
  while (std::getline(is, line)) {
    if (line.empty()) continue;
    if (line.front() == '[' && line.back() == ']') {
      section = line.substr(1, line.size() - 2);
      continue;
    }
    const size_t eq = line.find(" = ");
    if (eq == std::string::npos) continue;
    out[section + "." + line.substr(0, eq)] = line.substr(eq + 3);
  }
  return out;
}

ResolvedCaseDiff diff_resolved_cases(const std::string& old_dump, const Config& now) {
  const auto before = dump_entries(old_dump), after = dump_entries(now.dump());
  ResolvedCaseDiff d;
  for (const auto& [key, v] : before) {
    auto it = after.find(key);
    if (it == after.end())
      d.removed.push_back(key);
    else if (it->second != v)
      d.changed.push_back(key + " (" + v + " -> " + it->second + ")");
  }
  for (const auto& [key, v] : after)
    if (!before.count(key)) (now.has(key) ? d.added_given : d.added_default).push_back(key);
  return d;
}

}  // namespace osprey
