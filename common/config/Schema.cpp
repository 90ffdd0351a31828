#include "common/config/Schema.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/Error.hpp"

namespace sphdem::config {
namespace {

const char* typeName(ParamType t) {
  switch (t) {
    case ParamType::Real: return "number";
    case ParamType::Integer: return "integer";
    case ParamType::Boolean: return "boolean";
    case ParamType::String: return "string";
    case ParamType::Choice: return "name";
    case ParamType::Vec2: return "[x, y]";
    case ParamType::RealList: return "list of numbers";
    case ParamType::StringList: return "list of strings";
    case ParamType::Table: return "table";
    case ParamType::TableList: return "array of tables";
  }
  return "?";
}

std::string formatNumber(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

std::string sourceOf(const toml::node& n) {
  const auto& src = n.source();
  if (!src.begin) return {};
  return ":" + std::to_string(src.begin.line) + ":" + std::to_string(src.begin.column);
}

/// The value as written, for messages.
std::string shown(const toml::node& n) {
  std::ostringstream s;
  if (n.is_table()) return "a table";
  if (n.is_array_of_tables()) return "an array of tables";
  s << toml::toml_formatter{n, toml::format_flags::none};
  return s.str();
}

[[noreturn]] void fail(const Location& at, const toml::node* n, const std::string& what) {
  std::string where = at.file + (n ? sourceOf(*n) : std::string{});
  throw ConfigError(where + ": [" + at.table + "] " + what);
}

std::string quotedList(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) out += (i ? ", \"" : "\"") + names[i] + "\"";
  return out;
}

std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

double numberOf(const toml::node& n, const Location& at, const std::string& key,
                const std::string& unit) {
  if (auto v = n.value<double>(); v && (n.is_floating_point() || n.is_integer())) return *v;
  fail(at, &n,
       "key '" + key + "' must be a number" + (unit.empty() ? "" : " in " + unit) + ", got " +
           shown(n));
}

}  // namespace

std::string Location::describe() const { return file + ": [" + table + "]"; }

std::optional<std::string> closestMatch(const std::string& word,
                                        const std::vector<std::string>& candidates) {
  std::optional<std::string> best;
  std::size_t bestDistance = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const auto& c : candidates) {
    std::size_t d = editDistance(word, c);
    if (d < bestDistance) {
      bestDistance = d;
      best = c;
    }
  }
  return best;
}

// ---- Param modifiers -------------------------------------------------------------------------

Param& Param::required() {
  required_ = true;
  return *this;
}
Param& Param::unit(std::string u) {
  unit_ = std::move(u);
  return *this;
}
Param& Param::doc(std::string d) {
  doc_ = std::move(d);
  return *this;
}
Param& Param::min(double v) {
  min_ = v;
  minExclusive_ = false;
  return *this;
}
Param& Param::max(double v) {
  max_ = v;
  return *this;
}
Param& Param::positive() {
  min_ = 0.0;
  minExclusive_ = true;
  return *this;
}
Param& Param::minLength(std::size_t n) {
  minLength_ = n;
  return *this;
}

std::string Param::boundsText() const {
  std::string s;
  if (!choices_.empty()) return quotedList(choices_);
  if (min_) s += (minExclusive_ ? "> " : ">= ") + formatNumber(*min_);
  if (max_) s += (s.empty() ? "<= " : ", <= ") + formatNumber(*max_);
  if (minLength_ > 0) s += (s.empty() ? "" : "; ") + std::string("at least ") +
                           std::to_string(minLength_) + " entries";
  return s;
}

void Param::checkNumber(double v, const Location& at, const toml::node& n) const {
  bool ok = std::isfinite(v);
  if (ok && min_) ok = minExclusive_ ? v > *min_ : v >= *min_;
  if (ok && max_) ok = v <= *max_;
  if (!ok) {
    std::string bounds = boundsText();
    fail(at, &n,
         key_ + " = " + shown(n) + " is out of range: it must be " +
             (bounds.empty() ? std::string("finite") : bounds) +
             (unit_.empty() ? "" : " (" + unit_ + ")") + ".");
  }
}

// ---- declarations ----------------------------------------------------------------------------

Param& Schema::add(std::string key, ParamType type) {
  auto p = std::make_unique<Param>();
  p->key_ = std::move(key);
  p->type_ = type;
  params_.push_back(std::move(p));
  return *params_.back();
}

Param& Schema::real(std::string key, double& target) {
  Param& p = add(std::move(key), ParamType::Real);
  p.defaultText_ = [&target] { return formatNumber(target); };
  p.assign_ = [&target](const toml::node& n, const Location& at, const Param& self) {
    double v = numberOf(n, at, self.key_, self.unit_);
    self.checkNumber(v, at, n);
    target = v;
  };
  return p;
}

Param& Schema::integer(std::string key, long long& target) {
  Param& p = add(std::move(key), ParamType::Integer);
  p.defaultText_ = [&target] { return std::to_string(target); };
  p.assign_ = [&target](const toml::node& n, const Location& at, const Param& self) {
    if (!n.is_integer()) fail(at, &n, "key '" + self.key_ + "' must be an integer, got " + shown(n));
    long long v = *n.value<long long>();
    self.checkNumber(static_cast<double>(v), at, n);
    target = v;
  };
  return p;
}

Param& Schema::integer(std::string key, int& target) {
  Param& p = add(std::move(key), ParamType::Integer);
  p.defaultText_ = [&target] { return std::to_string(target); };
  p.assign_ = [&target](const toml::node& n, const Location& at, const Param& self) {
    if (!n.is_integer()) fail(at, &n, "key '" + self.key_ + "' must be an integer, got " + shown(n));
    long long v = *n.value<long long>();
    self.checkNumber(static_cast<double>(v), at, n);
    if (v > 2147483647LL || v < -2147483648LL)
      fail(at, &n, self.key_ + " = " + shown(n) + " does not fit a 32-bit integer");
    target = static_cast<int>(v);
  };
  return p;
}

Param& Schema::boolean(std::string key, bool& target) {
  Param& p = add(std::move(key), ParamType::Boolean);
  p.defaultText_ = [&target] { return target ? "true" : "false"; };
  p.assign_ = [&target](const toml::node& n, const Location& at, const Param& self) {
    if (!n.is_boolean())
      fail(at, &n, "key '" + self.key_ + "' must be true or false, got " + shown(n));
    target = *n.value<bool>();
  };
  return p;
}

Param& Schema::string(std::string key, std::string& target) {
  Param& p = add(std::move(key), ParamType::String);
  p.defaultText_ = [&target] { return "\"" + target + "\""; };
  p.assign_ = [&target](const toml::node& n, const Location& at, const Param& self) {
    if (!n.is_string()) fail(at, &n, "key '" + self.key_ + "' must be a string, got " + shown(n));
    target = *n.value<std::string>();
  };
  return p;
}

Param& Schema::choice(std::string key, std::string& target, std::vector<std::string> allowed) {
  Param& p = add(std::move(key), ParamType::Choice);
  p.choices_ = std::move(allowed);
  p.defaultText_ = [&target] { return "\"" + target + "\""; };
  p.assign_ = [&target](const toml::node& n, const Location& at, const Param& self) {
    if (!n.is_string())
      fail(at, &n, "key '" + self.key_ + "' must be one of " + quotedList(self.choices_) +
                       ", got " + shown(n));
    std::string v = *n.value<std::string>();
    if (std::find(self.choices_.begin(), self.choices_.end(), v) == self.choices_.end()) {
      auto guess = closestMatch(v, self.choices_);
      fail(at, &n,
           self.key_ + " = \"" + v + "\" is not a valid choice. Allowed: " +
               quotedList(self.choices_) + "." + (guess ? " Did you mean \"" + *guess + "\"?" : ""));
    }
    target = v;
  };
  return p;
}

Param& Schema::real(std::string key, std::optional<double>& target) {
  Param& p = add(std::move(key), ParamType::Real);
  p.defaultText_ = [] { return std::string("unset"); };
  p.assign_ = [&target](const toml::node& n, const Location& at, const Param& self) {
    double v = numberOf(n, at, self.key_, self.unit_);
    self.checkNumber(v, at, n);
    target = v;
  };
  return p;
}

Param& Schema::integer(std::string key, std::optional<int>& target) {
  Param& p = add(std::move(key), ParamType::Integer);
  p.defaultText_ = [] { return std::string("unset"); };
  p.assign_ = [&target](const toml::node& n, const Location& at, const Param& self) {
    if (!n.is_integer()) fail(at, &n, "key '" + self.key_ + "' must be an integer, got " + shown(n));
    long long v = *n.value<long long>();
    self.checkNumber(static_cast<double>(v), at, n);
    if (v > 2147483647LL || v < -2147483648LL)
      fail(at, &n, self.key_ + " = " + shown(n) + " does not fit a 32-bit integer");
    target = static_cast<int>(v);
  };
  return p;
}

Param& Schema::choice(std::string key, std::optional<std::string>& target,
                      std::vector<std::string> allowed) {
  std::string& holder = optionalChoices_.emplace_back();
  Param& p = choice(std::move(key), holder, std::move(allowed));
  p.defaultText_ = [] { return std::string("unset"); };
  auto assignString = p.assign_;
  p.assign_ = [&target, &holder, assignString](const toml::node& n, const Location& at,
                                               const Param& self) {
    assignString(n, at, self);
    target = holder;
  };
  return p;
}

Param& Schema::vec2(std::string key, std::array<double, 2>& target) {
  Param& p = add(std::move(key), ParamType::Vec2);
  p.defaultText_ = [&target] {
    return "[" + formatNumber(target[0]) + ", " + formatNumber(target[1]) + "]";
  };
  p.assign_ = [&target](const toml::node& n, const Location& at, const Param& self) {
    const toml::array* a = n.as_array();
    if (!a || a->size() != 2)
      fail(at, &n, "key '" + self.key_ + "' must be a pair [x, y]" +
                       (self.unit_.empty() ? "" : " in " + self.unit_) + ", got " + shown(n));
    for (std::size_t i = 0; i < 2; ++i) {
      double v = numberOf(*a->get(i), at, self.key_, self.unit_);
      self.checkNumber(v, at, n);
      target[i] = v;
    }
  };
  return p;
}

Param& Schema::realList(std::string key, std::vector<double>& target) {
  Param& p = add(std::move(key), ParamType::RealList);
  p.defaultText_ = [&target] {
    std::string s = "[";
    for (std::size_t i = 0; i < target.size(); ++i) s += (i ? ", " : "") + formatNumber(target[i]);
    return s + "]";
  };
  p.assign_ = [&target](const toml::node& n, const Location& at, const Param& self) {
    const toml::array* a = n.as_array();
    if (!a) fail(at, &n, "key '" + self.key_ + "' must be a list of numbers, got " + shown(n));
    if (a->size() < self.minLength_)
      fail(at, &n, "key '" + self.key_ + "' needs at least " + std::to_string(self.minLength_) +
                       " entries, got " + std::to_string(a->size()));
    std::vector<double> out;
    for (const auto& e : *a) {
      double v = numberOf(e, at, self.key_, self.unit_);
      self.checkNumber(v, at, e);
      out.push_back(v);
    }
    target = std::move(out);
  };
  return p;
}

Param& Schema::stringList(std::string key, std::vector<std::string>& target) {
  Param& p = add(std::move(key), ParamType::StringList);
  p.defaultText_ = [&target] {
    std::string s = "[";
    for (std::size_t i = 0; i < target.size(); ++i) s += (i ? ", \"" : "\"") + target[i] + "\"";
    return s + "]";
  };
  p.assign_ = [&target](const toml::node& n, const Location& at, const Param& self) {
    const toml::array* a = n.as_array();
    if (!a) fail(at, &n, "key '" + self.key_ + "' must be a list of strings, got " + shown(n));
    if (a->size() < self.minLength_)
      fail(at, &n, "key '" + self.key_ + "' needs at least " + std::to_string(self.minLength_) +
                       " entries, got " + std::to_string(a->size()));
    std::vector<std::string> out;
    for (const auto& e : *a) {
      if (!e.is_string())
        fail(at, &e, "key '" + self.key_ + "' must be a list of strings; an entry is " +
                         shown(e));
      out.push_back(*e.value<std::string>());
    }
    target = std::move(out);
  };
  return p;
}

Param& Schema::addTable(std::string key, ParamType type, std::function<void(Schema&)> bind,
                        std::function<std::shared_ptr<Schema>()> docSchema) {
  Param& p = add(std::move(key), type);
  p.docSchema_ = docSchema();
  p.defaultText_ = [] { return std::string{}; };
  p.assign_ = [bind](const toml::node& n, const Location& at, const Param& self) {
    const toml::table* t = n.as_table();
    if (!t) fail(at, &n, "key '" + self.key_ + "' must be a table, got " + shown(n));
    Schema sub;
    bind(sub);
    sub.parse(*t, Location{at.file, at.table + "." + self.key_});
  };
  return p;
}

Param& Schema::addTableList(std::string key, std::function<void()> clear,
                            std::function<void(Schema&)> bindNew,
                            std::function<std::shared_ptr<Schema>()> docSchema) {
  Param& p = add(std::move(key), ParamType::TableList);
  p.docSchema_ = docSchema();
  p.defaultText_ = [] { return std::string("none"); };
  p.assign_ = [clear, bindNew](const toml::node& n, const Location& at, const Param& self) {
    const toml::array* a = n.as_array();
    if (!a || !a->is_array_of_tables())
      fail(at, &n, "key '" + self.key_ + "' must be an array of tables ([[" + at.table + "." +
                       self.key_ + "]]), got " + shown(n));
    if (a->size() < self.minLength_)
      fail(at, &n, "needs at least " + std::to_string(self.minLength_) + " [[" + at.table + "." +
                       self.key_ + "]] entries, got " + std::to_string(a->size()));
    clear();
    for (std::size_t i = 0; i < a->size(); ++i) {
      Schema sub;
      bindNew(sub);
      sub.parse(*a->get(i)->as_table(),
                Location{at.file, at.table + "." + self.key_ + " #" + std::to_string(i + 1)});
    }
  };
  return p;
}

// ---- parsing and reference -------------------------------------------------------------------

std::vector<std::string> Schema::keys() const {
  std::vector<std::string> k;
  for (const auto& p : params_) k.push_back(p->key_);
  return k;
}

void Schema::parse(const toml::table& table, const Location& at) const {
  for (const auto& [k, node] : table) {
    std::string key{k.str()};
    auto it = std::find_if(params_.begin(), params_.end(),
                           [&](const auto& p) { return p->key_ == key; });
    if (it == params_.end()) {
      auto guess = closestMatch(key, keys());
      std::string where = at.file + sourceOf(node);
      throw ConfigError(where + ": [" + at.table + "] unknown key '" + key + "'." +
                        (guess ? " Did you mean '" + *guess + "'?" : "") +
                        " Valid keys: " + quotedList(keys()) + ".");
    }
  }
  for (const auto& p : params_) {
    const toml::node* n = table.get(p->key_);
    if (!n) {
      if (p->required_)
        throw ConfigError(at.file + ": [" + at.table + "] missing required key '" + p->key_ +
                          "' (" + typeName(p->type_) + (p->unit_.empty() ? "" : ", " + p->unit_) +
                          ": " + p->doc_ + ").");
      continue;
    }
    p->assign_(*n, at, *p);
  }
}

std::string Schema::markdown(const std::string& heading) const {
  std::ostringstream out;
  out << "### `[" << heading << "]`\n\n";
  if (!doc_.empty()) out << doc_ << "\n\n";
  out << "| key | type | default | allowed | unit | description |\n";
  out << "|---|---|---|---|---|---|\n";
  for (const auto& p : params_) {
    std::string def = p->required_ ? "**required**" : p->defaultText_();
    if (!def.empty() && !p->required_) def = "`" + def + "`";
    out << "| `" << p->key_ << "` | " << typeName(p->type_) << " | " << def << " | "
        << p->boundsText() << " | " << p->unit_ << " | " << p->doc_ << " |\n";
  }
  out << "\n";
  for (const auto& p : params_) {
    if (!p->docSchema_) continue;
    std::string sub = heading + "." + p->key_;
    out << p->docSchema_->markdown(p->type_ == ParamType::TableList ? "[" + sub + "]" : sub);
  }
  return out.str();
}

}  // namespace sphdem::config
