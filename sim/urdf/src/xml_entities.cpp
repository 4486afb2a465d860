#include "xml_entities.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <stdexcept>
#include <string_view>

namespace softfinger::sim::detail {
namespace {

// Length of the entity reference at text[i] (text[i] == '&'), 0 if it is not one.
std::size_t entity_reference_length(std::string_view text, std::size_t i) {
  const std::string_view rest = text.substr(i);
  for (const std::string_view named : {"&amp;", "&lt;", "&gt;", "&quot;", "&apos;"})
    if (rest.starts_with(named)) return named.size();
  if (!rest.starts_with("&#")) return 0;
  const bool hex = rest.starts_with("&#x");
  std::size_t k = hex ? 3 : 2;
  const std::size_t first_digit = k;
  while (k < rest.size() && (hex ? std::isxdigit(static_cast<unsigned char>(rest[k]))
                                 : std::isdigit(static_cast<unsigned char>(rest[k]))))
    ++k;
  return k > first_digit && k < rest.size() && rest[k] == ';' ? k + 1 : 0;
}

// Where the markup that starts at text[i] ('<') ends, for markup the parsers take as it is:
// comments, CDATA, processing instructions and declarations (npos: it runs to the end). i itself
// for an element tag, whose attribute values are entity-processed.
std::size_t end_of_unprocessed_markup(std::string_view text, std::size_t i) {
  constexpr std::array<std::pair<std::string_view, std::string_view>, 3> kinds{
      {{"<!--", "-->"}, {"<![CDATA[", "]]>"}, {"<?", "?>"}}};
  const std::string_view rest = text.substr(i);
  for (const auto& [open, close] : kinds)
    if (rest.starts_with(open)) {
      const std::size_t end = text.find(close, i + open.size());
      return end == std::string_view::npos ? end : end + close.size();
    }
  if (rest.starts_with("<!")) {  // a declaration (<!DOCTYPE ...>)
    const std::size_t end = text.find('>', i);
    return end == std::string_view::npos ? end : end + 1;
  }
  return i;
}

long line_of(std::string_view text, std::size_t i) {
  return 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(i), '\n');
}

}  // namespace

void require_known_entities(const std::string& xml_text, const std::string& source) {
  const std::string_view text = xml_text;
  for (std::size_t i = 0; i < text.size();) {
    if (text[i] == '<') {
      const std::size_t end = end_of_unprocessed_markup(text, i);
      if (end == std::string_view::npos) return;  // the XML parse reports the unclosed markup
      if (end != i) {
        i = end;
        continue;
      }
      // An element's name follows '<' at once. TinyXML2 skips white space there and reads
      // "< axis .../>" as <axis>, TinyXML 1 takes it as text and drops the element.
      if (i + 1 < text.size() && std::isspace(static_cast<unsigned char>(text[i + 1])))
        throw std::invalid_argument(source + ":" + std::to_string(line_of(text, i)) +
                                    ": '<' followed by white space (an element's name follows '<' at once)");
    } else if (text[i] == '&' && entity_reference_length(text, i) == 0) {
      throw std::invalid_argument(source + ":" + std::to_string(line_of(text, i)) +
                                  ": '&' that starts no XML entity reference (write &amp; for '&')");
    }
    ++i;
  }
}

}  // namespace softfinger::sim::detail
