#pragma once

// SHA-256 (OpenSSL's EVP): a checkpoint's content hash and a model file's identity. Torch-free.

#include <string>

namespace ictus
{

/** The SHA-256 of bytes as 64 lowercase hex digits. */
std::string sha256Hex (const std::string& bytes);

/** The SHA-256 of a file's bytes, read in blocks, as 64 lowercase hex digits; ictus::Error when it cannot be read. */
std::string fileSha256 (const std::string& path);

} // namespace ictus
