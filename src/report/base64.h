// Base64 (RFC 4648) for embedding images in the self-contained report page.
#pragma once
#include <string>
#include <string_view>

namespace tinopt {

std::string base64_encode(std::string_view bytes);

}  // namespace tinopt
