#pragma once
// Declared case-file parameters: each key is declared once, with its type, default or
// "required", bounds, unit and a one-line doc. The same declarations parse a TOML table into a
// typed struct, reject unknown keys (suggesting the closest valid one), and print the Markdown
// reference (`<program> --config-reference`).
//
// Usage, in the module that owns the struct:
//   void declare(config::Schema& s, SolidParams& p) {
//     s.real("density", p.density).unit("kg/m^3").positive().doc("Solid density");
//     s.choice("contact", p.contact, {"linear"}).doc("Contact law");
//   }
// The default of a key that is not `required()` is the member's initial value.
#include <array>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace toml {
inline namespace v3 {
class node;
class table;
}  // namespace v3
}  // namespace toml

namespace sphdem::config {

enum class ParamType { Real, Integer, Boolean, String, Choice, Vec2, RealList, StringList, Table,
                       TableList };

/// Where a table sits, for messages: "configs/gate.toml: [solid.walls #2]".
struct Location {
  std::string file;
  std::string table;
  std::string describe() const;
};

class Schema;

/// One declared key. Chain the modifiers after the declaration.
class Param {
 public:
  Param& required();
  Param& unit(std::string u);
  Param& doc(std::string d);
  /// Inclusive lower/upper bounds (numbers, and the elements of lists).
  Param& min(double v);
  Param& max(double v);
  /// Exclusive bound: value > 0.
  Param& positive();
  Param& nonNegative() { return min(0.0); }
  /// For lists: the exact number of elements, or at least n.
  Param& minLength(std::size_t n);

 private:
  friend class Schema;
  std::string key_;
  ParamType type_ = ParamType::Real;
  bool required_ = false;
  std::string unit_;
  std::string doc_;
  std::optional<double> min_;
  std::optional<double> max_;
  bool minExclusive_ = false;
  std::size_t minLength_ = 0;
  std::vector<std::string> choices_;
  std::function<std::string()> defaultText_;
  std::function<void(const toml::node&, const Location&, const Param&)> assign_;
  std::shared_ptr<Schema> docSchema_;  // element schema of a Table/TableList, for the reference
  std::string boundsText() const;
  void checkNumber(double v, const Location& at, const toml::node& n) const;
};

class Schema {
 public:
  explicit Schema(std::string doc = {}) : doc_(std::move(doc)) {}

  Param& real(std::string key, double& target);
  Param& integer(std::string key, long long& target);
  Param& integer(std::string key, int& target);
  Param& boolean(std::string key, bool& target);
  Param& string(std::string key, std::string& target);
  /// A model or mode chosen by name; anything else is an error listing the valid names.
  Param& choice(std::string key, std::string& target, std::vector<std::string> allowed);
  /// Keys that may be left unset, the code choosing a value then (e.g. an acceleration's
  /// parameters, each method with its own default): std::nullopt unless the file sets them.
  /// The reference shows their default as "unset"; say in the doc what unset means.
  Param& real(std::string key, std::optional<double>& target);
  Param& integer(std::string key, std::optional<int>& target);
  Param& choice(std::string key, std::optional<std::string>& target,
                std::vector<std::string> allowed);
  /// A 2-vector written [x, y].
  Param& vec2(std::string key, std::array<double, 2>& target);
  Param& realList(std::string key, std::vector<double>& target);
  Param& stringList(std::string key, std::vector<std::string>& target);

  /// A sub-table `[section.key]` parsed by `declare(schema, element)`.
  template <class T>
  Param& table(std::string key, T& target, std::function<void(Schema&, T&)> declare) {
    return addTable(std::move(key), ParamType::Table, [&target, declare](Schema& s) {
      declare(s, target);
    }, [declare] { return docOf<T>(declare); });
  }

  /// An array of tables `[[section.key]]`, each element parsed by `declare(schema, element)`.
  /// Absent means empty unless required().
  template <class T>
  Param& tableList(std::string key, std::vector<T>& target,
                   std::function<void(Schema&, T&)> declare) {
    return addTableList(
        std::move(key),
        [&target] { target.clear(); },
        [&target, declare](Schema& s) {
          target.emplace_back();
          declare(s, target.back());
        },
        [declare] { return docOf<T>(declare); });
  }

  /// Parses `table` into the bound targets. Throws ConfigError on an unknown key, a missing
  /// required key, a wrong type or an out-of-range value, naming file, table, key and value.
  void parse(const toml::table& table, const Location& at) const;

  /// The Markdown reference of every key, `heading` being the table's name.
  std::string markdown(const std::string& heading) const;

  const std::string& doc() const { return doc_; }
  std::vector<std::string> keys() const;

 private:
  std::string doc_;
  std::vector<std::unique_ptr<Param>> params_;
  std::deque<std::string> optionalChoices_;  // what an optional choice is parsed into first

  Param& add(std::string key, ParamType type);
  Param& addTable(std::string key, ParamType type, std::function<void(Schema&)> bind,
                  std::function<std::shared_ptr<Schema>()> docSchema);
  Param& addTableList(std::string key, std::function<void()> clear,
                      std::function<void(Schema&)> bindNew,
                      std::function<std::shared_ptr<Schema>()> docSchema);
  template <class T>
  static std::shared_ptr<Schema> docOf(const std::function<void(Schema&, T&)>& declare) {
    // Declarations bind to references, so the doc schema keeps a default element alive.
    struct Holder : Schema {
      T element{};
    };
    auto h = std::make_shared<Holder>();
    declare(*h, h->element);
    return h;
  }
};

/// The closest of `candidates` to `word` by edit distance, if it is close enough to be a
/// plausible typo.
std::optional<std::string> closestMatch(const std::string& word,
                                        const std::vector<std::string>& candidates);

}  // namespace sphdem::config
