#pragma once
// Small text helpers shared by the writers of XML (URDF) and HTML (image-diff pages).
#include <cstdio>
#include <string>
#include <string_view>

namespace skinbot {

/// `text` with & < > " ' replaced by their XML/HTML character references (valid in element
/// text and in single- or double-quoted attributes).
inline std::string xmlEscape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

/// One number printed with a printf format taking a double (e.g. "%.4g").
inline std::string formatDouble(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

}  // namespace skinbot
