#pragma once
// A file's identity for the session's caches: changes to the file (its size or time)
// make a new entry; "default" (built in) is itself.
#include <string>

namespace pem::api {

std::string file_key(const std::string& path);

}  // namespace pem::api
