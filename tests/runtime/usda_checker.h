// A checker for USD text layers (.usda), written from the grammar in the USD documentation
// (openusd.org: "USD file formats", the crate of Sdf text syntax) for the subset our exporter
// uses, independent of the writer: it tokenises and parses the whole file into prims and
// properties, and checks
//   - the header "#usda 1.0", layer metadata keys and value kinds;
//   - prim specifiers (def/over/class), type names, quoted names, metadata, nesting;
//   - attribute declarations: [uniform] type[[]] name[.timeSamples|.connect] [= value];
//     that each value has the shape of its declared type (int[] of integers, point3f[] of
//     3-tuples, texCoord2f[] of 2-tuples, token/string quoted, asset @...@, bool 0/1 ...),
//     time samples as { time: value, ... } with increasing times;
//   - relationships and connections pointing at prims/properties that exist in the layer.
// Errors are reported as "line N: reason". Test support only.
#pragma once

#include <cctype>
#include <cstdlib>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace usda {

struct Value {
  enum Kind { kNumber, kString, kAsset, kPath, kTuple, kArray, kDict, kNone } kind = kNone;
  double number = 0;
  bool integer = false;
  std::string text;                                  // string, asset, path
  std::vector<Value> items;                          // tuple, array
  std::vector<std::pair<double, Value>> samples;     // time samples
  std::vector<std::pair<std::string, Value>> dict;   // metadata dictionaries
};

struct Property {
  bool relationship = false, uniform = false;
  std::string type;     // "point3f[]" ...
  std::string name;     // "points", "primvars:st"
  std::string suffix;   // "", "timeSamples", "connect"
  bool has_value = false;
  Value value;
  std::map<std::string, Value> metadata;
  int line = 0;
};

struct Prim {
  std::string specifier, type, name, path;
  std::map<std::string, Value> metadata;
  std::vector<Property> properties;
  std::vector<std::unique_ptr<Prim>> children;
  const Property* find(const std::string& name, const std::string& suffix = "") const {
    for (const Property& p : properties)
      if (p.name == name && p.suffix == suffix) return &p;
    return nullptr;
  }
  const Prim* child(const std::string& n) const {
    for (const auto& c : children)
      if (c->name == n) return c.get();
    return nullptr;
  }
};

struct Layer {
  std::map<std::string, Value> metadata;
  std::vector<std::unique_ptr<Prim>> prims;
  const Prim* at(const std::string& path) const {
    // "/A/B"
    const Prim* cur = nullptr;
    std::size_t i = 1;
    while (i <= path.size()) {
      std::size_t j = path.find('/', i);
      if (j == std::string::npos) j = path.size();
      const std::string name = path.substr(i, j - i);
      const Prim* next = nullptr;
      if (!cur) {
        for (const auto& p : prims)
          if (p->name == name) next = p.get();
      } else {
        next = cur->child(name);
      }
      if (!next) return nullptr;
      cur = next;
      i = j + 1;
    }
    return cur;
  }
};

class Parser {
 public:
  explicit Parser(std::string_view text) : s_(text) {}

  Layer parse() {
    Layer layer;
    if (s_.substr(0, 10) != "#usda 1.0\n") fail("the first line must be '#usda 1.0'");
    pos_ = 10;
    line_ = 2;
    skip();
    if (peek() == '(') layer.metadata = metadata(true);
    while (skip(), pos_ < s_.size()) layer.prims.push_back(prim(""));
    for (const auto& p : layer.prims) check_prim(layer, *p);
    return layer;
  }

 private:
  [[noreturn]] void fail(const std::string& why) const {
    throw std::runtime_error("line " + std::to_string(line_) + ": " + why);
  }
  char peek() const { return pos_ < s_.size() ? s_[pos_] : '\0'; }
  void skip() {
    while (pos_ < s_.size()) {
      const char c = s_[pos_];
      if (c == '\n') ++line_, ++pos_;
      else if (c == ' ' || c == '\t' || c == '\r') ++pos_;
      else if (c == '#') { while (pos_ < s_.size() && s_[pos_] != '\n') ++pos_; }
      else break;
    }
  }
  void expect(char c) {
    skip();
    if (peek() != c) fail(std::string("expected '") + c + "'");
    ++pos_;
  }
  bool accept(char c) {
    skip();
    if (peek() != c) return false;
    ++pos_;
    return true;
  }
  std::string identifier() {
    // Namespaced identifiers: a:b:c, letters, digits, '_'.
    skip();
    const std::size_t b = pos_;
    if (!(std::isalpha(static_cast<unsigned char>(peek())) || peek() == '_')) fail("expected an identifier");
    while (pos_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '_' || s_[pos_] == ':'))
      ++pos_;
    return std::string(s_.substr(b, pos_ - b));
  }
  std::string quoted() {
    skip();
    if (peek() != '"') fail("expected a quoted string");
    ++pos_;
    std::string out;
    while (pos_ < s_.size() && s_[pos_] != '"') {
      if (s_[pos_] == '\n') fail("newline inside a string");
      if (s_[pos_] == '\\' && pos_ + 1 < s_.size()) ++pos_;
      out += s_[pos_++];
    }
    if (pos_ >= s_.size()) fail("unterminated string");
    ++pos_;
    return out;
  }
  Value number() {
    skip();
    const char* b = s_.data() + pos_;
    char* e = nullptr;
    const double v = std::strtod(b, &e);
    if (e == b) fail("expected a number");
    Value out;
    out.kind = Value::kNumber;
    out.number = v;
    const std::string_view tok(b, std::size_t(e - b));
    out.integer = tok.find_first_of(".eE") == std::string_view::npos && tok.find("inf") == std::string_view::npos &&
                  tok.find("nan") == std::string_view::npos;
    pos_ += std::size_t(e - b);
    return out;
  }
  Value value() {
    skip();
    const char c = peek();
    Value v;
    if (c == '"') {
      v.kind = Value::kString;
      v.text = quoted();
    } else if (c == '@') {
      ++pos_;
      const std::size_t e = s_.find('@', pos_);
      if (e == std::string_view::npos || s_.substr(pos_, e - pos_).find('\n') != std::string_view::npos)
        fail("unterminated asset path");
      v.kind = Value::kAsset;
      v.text = std::string(s_.substr(pos_, e - pos_));
      pos_ = e + 1;
    } else if (c == '<') {
      ++pos_;
      const std::size_t e = s_.find('>', pos_);
      if (e == std::string_view::npos) fail("unterminated path");
      v.kind = Value::kPath;
      v.text = std::string(s_.substr(pos_, e - pos_));
      pos_ = e + 1;
    } else if (c == '(' || c == '[') {
      ++pos_;
      v.kind = c == '(' ? Value::kTuple : Value::kArray;
      const char close = c == '(' ? ')' : ']';
      if (!accept(close)) {
        do v.items.push_back(value());
        while (accept(','));
        expect(close);
      }
      if (v.kind == Value::kTuple && v.items.empty()) fail("empty tuple");
    } else if (c == '{') {
      ++pos_;
      v.kind = Value::kDict;
      while (!accept('}')) {
        const Value t = number();
        expect(':');
        v.samples.emplace_back(t.number, value());
        if (!accept(',')) {
          expect('}');
          break;
        }
      }
    } else if (c == '-' || c == '+' || c == '.' || std::isdigit(static_cast<unsigned char>(c))) {
      v = number();
    } else {
      fail("expected a value");
    }
    return v;
  }
  std::map<std::string, Value> metadata(bool layer) {
    expect('(');
    std::map<std::string, Value> out;
    while (!accept(')')) {
      skip();
      if (peek() == '"') {  // a bare string is the doc
        Value doc;
        doc.kind = Value::kString;
        doc.text = quoted();
        out["doc"] = doc;
        continue;
      }
      std::string key = identifier();
      if (key == "prepend" || key == "append" || key == "delete") key += " " + identifier();
      expect('=');
      if (out.count(key)) fail("metadata '" + key + "' given twice");
      out[key] = value();
      (void)layer;
    }
    return out;
  }
  std::unique_ptr<Prim> prim(const std::string& parent) {
    auto p = std::make_unique<Prim>();
    p->specifier = identifier();
    if (p->specifier != "def" && p->specifier != "over" && p->specifier != "class") fail("expected def, over or class");
    skip();
    if (peek() != '"') p->type = identifier();
    p->name = quoted();
    if (p->name.empty() || !(std::isalpha(static_cast<unsigned char>(p->name[0])) || p->name[0] == '_')) fail("bad prim name");
    for (char ch : p->name)
      if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_')) fail("bad prim name '" + p->name + "'");
    p->path = parent + "/" + p->name;
    skip();
    if (peek() == '(') p->metadata = metadata(false);
    expect('{');
    while (!accept('}')) {
      skip();
      const std::size_t save = pos_;
      const int save_line = line_;
      const std::string word = identifier();
      if (word == "def" || word == "over" || word == "class") {
        pos_ = save;
        line_ = save_line;
        p->children.push_back(prim(p->path));
      } else {
        pos_ = save;
        line_ = save_line;
        p->properties.push_back(property());
      }
    }
    return p;
  }
  Property property() {
    Property pr;
    pr.line = line_;
    std::string word = identifier();
    if (word == "rel") {
      pr.relationship = true;
      pr.name = identifier();
      if (accept('=')) {
        pr.has_value = true;
        pr.value = value();
      }
      return pr;
    }
    if (word == "uniform") {
      pr.uniform = true;
      word = identifier();
    }
    pr.type = word;
    skip();
    if (s_.substr(pos_, 2) == "[]") {
      pr.type += "[]";
      pos_ += 2;
    }
    std::string name = identifier();
    if (accept('.')) pr.suffix = identifier();
    if (!pr.suffix.empty() && pr.suffix != "timeSamples" && pr.suffix != "connect") fail("unknown property suffix");
    pr.name = name;
    if (accept('=')) {
      pr.has_value = true;
      pr.value = value();
    }
    skip();
    if (peek() == '(') pr.metadata = metadata(false);
    return pr;
  }

  // Shape of one value of scalar type `t`.
  bool shape_ok(const std::string& t, const Value& v) const {
    static const std::map<std::string, int> tuple_size = {
        {"point3f", 3}, {"normal3f", 3}, {"vector3f", 3}, {"float3", 3}, {"color3f", 3}, {"double3", 3},
        {"texCoord2f", 2}, {"float2", 2}, {"double2", 2}};
    if (auto it = tuple_size.find(t); it != tuple_size.end()) {
      if (v.kind != Value::kTuple || v.items.size() != std::size_t(it->second)) return false;
      for (const Value& x : v.items)
        if (x.kind != Value::kNumber) return false;
      return true;
    }
    if (t == "int") return v.kind == Value::kNumber && v.integer;
    if (t == "bool") return v.kind == Value::kNumber && v.integer && (v.number == 0 || v.number == 1);
    if (t == "float" || t == "double") return v.kind == Value::kNumber;
    if (t == "token" || t == "string") return v.kind == Value::kString;
    if (t == "asset") return v.kind == Value::kAsset;
    throw std::runtime_error("line " + std::to_string(line_) + ": type '" + t + "' is not one the checker knows");
  }
  bool typed_ok(const std::string& type, const Value& v) const {
    if (type.size() > 2 && type.substr(type.size() - 2) == "[]") {
      if (v.kind != Value::kArray) return false;
      const std::string t = type.substr(0, type.size() - 2);
      for (const Value& x : v.items)
        if (!shape_ok(t, x)) return false;
      return true;
    }
    return shape_ok(type, v);
  }
  void check_prim(const Layer& layer, const Prim& p) {
    for (const Property& pr : p.properties) {
      line_ = pr.line;
      if (pr.relationship) {
        if (pr.has_value && (pr.value.kind != Value::kPath || !layer.at(pr.value.text)))
          fail("relationship " + pr.name + " targets a prim that is not in the layer");
        continue;
      }
      if (!pr.has_value) continue;
      if (pr.suffix == "connect") {
        if (pr.value.kind != Value::kPath) fail(pr.name + ".connect needs a path");
        const std::size_t dot = pr.value.text.rfind('.');
        const Prim* target = dot == std::string::npos ? nullptr : layer.at(pr.value.text.substr(0, dot));
        if (!target || !target->find(pr.value.text.substr(dot + 1)))
          fail(pr.name + ".connect targets '" + pr.value.text + "', which is not in the layer");
        continue;
      }
      if (pr.suffix == "timeSamples") {
        if (pr.value.kind != Value::kDict) fail(pr.name + ".timeSamples needs { time: value, ... }");
        for (std::size_t i = 0; i < pr.value.samples.size(); ++i) {
          if (i && !(pr.value.samples[i].first > pr.value.samples[i - 1].first)) fail("time samples do not increase");
          if (!typed_ok(pr.type, pr.value.samples[i].second))
            fail(pr.name + " sample " + std::to_string(i) + " is not a " + pr.type);
        }
        continue;
      }
      if (!typed_ok(pr.type, pr.value)) fail(pr.name + " is not a " + pr.type);
    }
    for (const auto& c : p.children) check_prim(layer, *c);
  }

  std::string_view s_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

inline Layer parse(std::string_view text) { return Parser(text).parse(); }

}  // namespace usda
