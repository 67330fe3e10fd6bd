#include "segue/util/XmlText.h"

#include <cstdint>

namespace segue {
namespace {

constexpr std::string_view kReplacement = "\xEF\xBF\xBD";  // U+FFFD

// The length of the UTF-8 sequence starting at `text[i]` when it is valid (no overlong forms,
// no surrogates, at most U+10FFFF), else 0.
std::size_t validSequence(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<std::uint8_t>(text[i + k]); };
  const std::uint8_t lead = byte(0);
  std::size_t length = 0;
  std::uint32_t minimum = 0;
  std::uint32_t code = 0;
  if (lead < 0x80U) return 1;
  if ((lead & 0xE0U) == 0xC0U) {
    length = 2, minimum = 0x80U, code = lead & 0x1FU;
  } else if ((lead & 0xF0U) == 0xE0U) {
    length = 3, minimum = 0x800U, code = lead & 0x0FU;
  } else if ((lead & 0xF8U) == 0xF0U) {
    length = 4, minimum = 0x10000U, code = lead & 0x07U;
  } else {
    return 0;
  }
  if (i + length > text.size()) return 0;
  for (std::size_t k = 1; k < length; ++k) {
    if ((byte(k) & 0xC0U) != 0x80U) return 0;
    code = (code << 6U) | (byte(k) & 0x3FU);
  }
  const bool surrogate = code >= 0xD800U && code <= 0xDFFFU;
  // U+FFFE and U+FFFF are not characters in XML either.
  if (code < minimum || code > 0x10FFFFU || surrogate || code == 0xFFFEU || code == 0xFFFFU) {
    return 0;
  }
  return length;
}

}  // namespace

std::string printableUtf8(std::string_view text, bool keepLineBreaks) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t length = validSequence(text, i);
    if (length == 0) {
      out += kReplacement;
      ++i;
      continue;
    }
    const auto c = static_cast<std::uint8_t>(text[i]);
    const bool lineBreak = c == '\t' || c == '\n' || c == '\r';
    if (length == 1 && c < 0x20U && !(lineBreak && keepLineBreaks)) {
      out += kReplacement;
    } else {
      out.append(text.substr(i, length));
    }
    i += length;
  }
  return out;
}

std::string xmlEscaped(std::string_view text) {
  const std::string printable = printableUtf8(text);
  std::string out;
  out.reserve(printable.size());
  for (char c : printable) {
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
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string shortenedUtf8(std::string_view text, std::size_t maxBytes) {
  std::string printable = printableUtf8(text);
  if (printable.size() <= maxBytes) return printable;
  std::size_t cut = maxBytes > 3 ? maxBytes - 3 : 0;
  // Back to the start of a character.
  while (cut > 0 && (static_cast<std::uint8_t>(printable[cut]) & 0xC0U) == 0x80U)
    --cut;
  printable.resize(cut);
  return printable + "...";
}

}  // namespace segue
