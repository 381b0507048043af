#pragma once
// Text from outside (file and folder names, keys and values of input files,
// the bytes a parser quotes) made safe to print: every message and every line
// of normal output that shows such text passes it through printable(), so a
// name cannot drive the terminal it is printed on.

#include <string>
#include <string_view>

namespace cot {

// `text` with control characters (C0, DEL and the C1 controls U+0080..U+009F)
// and bytes that are not part of well-formed UTF-8 (a lone 0x9B, which some
// terminals take as a C1 control, a cut or overlong sequence, a surrogate)
// written as \xNN, the byte or the control's code point. Printable UTF-8
// ("é", "→") is kept as it is.
std::string printable(std::string_view text);

}  // namespace cot
