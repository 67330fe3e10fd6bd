#pragma once
// Names placed in files other programs parse (GraphML and SVG as XML, Graphviz DOT): whatever a
// capture or clip is called, the file stays valid. Characters those formats cannot hold (control
// characters, bytes that are not UTF-8) become U+FFFD, the replacement character.

#include <cstddef>
#include <string>
#include <string_view>

namespace segue {

// Valid UTF-8 with no control character but tab, line feed and carriage return (when
// `keepLineBreaks`; else those too are replaced).
std::string printableUtf8(std::string_view text, bool keepLineBreaks = true);

// Text placed in XML 1.0 (GraphML, SVG): printable, with the five predefined entities escaped.
std::string xmlEscaped(std::string_view text);

// At most `maxBytes` bytes of valid UTF-8, cut at a character boundary and ended with "..." when
// shortened (a label drawn or parsed by a program with its own limits: Graphviz refuses strings
// over 16,384 characters).
std::string shortenedUtf8(std::string_view text, std::size_t maxBytes);

}  // namespace segue
