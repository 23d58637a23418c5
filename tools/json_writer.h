// A minimal JSON writer for the command-line tool's reports (objects, numbers, strings).
#ifndef QMS_TOOLS_JSON_WRITER_H
#define QMS_TOOLS_JSON_WRITER_H

#include <cmath>
#include <iomanip>
#include <map>
#include <ostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace qms_tools {

// A JSON value kept as already-serialized text; objects keep insertion order.
class Json
{
public:
  Json() : text_("null") {}
  Json(bool b) : text_(b ? "true" : "false") {}
  Json(int v) : text_(std::to_string(v)) {}
  Json(long v) : text_(std::to_string(v)) {}
  Json(long long v) : text_(std::to_string(v)) {}
  Json(unsigned v) : text_(std::to_string(v)) {}
  Json(unsigned long v) : text_(std::to_string(v)) {}
  Json(unsigned long long v) : text_(std::to_string(v)) {}
  Json(double v)
  {
    if(!std::isfinite(v)) { text_ = "null"; return; }
    std::ostringstream os;
    os << std::setprecision(10) << v;
    text_ = os.str();
  }
  Json(const char* s) : Json(std::string(s)) {}
  Json(const std::string& s)
  {
    std::string o = "\"";
    for(char c : s) {
      switch(c) {
        case '"': o += "\\\""; break;
        case '\\': o += "\\\\"; break;
        case '\n': o += "\\n"; break;
        case '\t': o += "\\t"; break;
        default:
          if(static_cast<unsigned char>(c) < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            o += buf;
          } else o += c;
      }
    }
    text_ = o + "\"";
  }
  template <class K, class V>
  static Json object_of(const std::map<K, V>& m)
  {
    Json j = object();
    for(const auto& kv : m) j.set(std::to_string(kv.first), Json(kv.second));
    return j;
  }
  static Json object() { Json j; j.text_.clear(); j.is_object_ = true; return j; }
  static Json array() { Json j; j.text_.clear(); j.is_array_ = true; return j; }
  Json& set(const std::string& key, const Json& value)
  {
    members_.emplace_back(key, value);
    return *this;
  }
  Json& push(const Json& value)
  {
    members_.emplace_back(std::string(), value);
    return *this;
  }
  void write(std::ostream& os, int indent = 0) const
  {
    const std::string pad(std::size_t(indent + 2), ' '), end(std::size_t(indent), ' ');
    if(is_object_ || is_array_) {
      os << (is_object_ ? "{" : "[");
      for(std::size_t i = 0; i < members_.size(); ++i) {
        os << (i ? ",\n" : "\n") << pad;
        if(is_object_) os << Json(members_[i].first).text_ << ": ";
        members_[i].second.write(os, indent + 2);
      }
      if(!members_.empty()) os << "\n" << end;
      os << (is_object_ ? "}" : "]");
    } else {
      os << text_;
    }
  }

private:
  std::string text_;
  bool is_object_ = false, is_array_ = false;
  std::vector<std::pair<std::string, Json> > members_;
};

} // namespace qms_tools

#endif
