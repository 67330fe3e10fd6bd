#pragma once
// Text placed in XML (GraphML, SVG): the five predefined entities escaped.

#include <string>
#include <string_view>

namespace segue {

std::string xmlEscaped(std::string_view text);

}  // namespace segue
