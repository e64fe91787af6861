#include "core/Sha256.h"

#include "ictus/Error.h"

#include <openssl/evp.h>

#include <fstream>
#include <memory>
#include <vector>

namespace ictus
{

namespace
{
std::string hexOf (const unsigned char* digest, unsigned int length)
{
    static const char* hex = "0123456789abcdef";
    std::string out;
    for (unsigned int i = 0; i < length; ++i)
        out += { hex[digest[i] >> 4], hex[digest[i] & 15] };
    return out;
}
} // namespace

std::string sha256Hex (const std::string& bytes)
{
    unsigned char digest[EVP_MAX_MD_SIZE];
    unsigned int length = 0;
    if (EVP_Digest (bytes.data(), bytes.size(), digest, &length, EVP_sha256(), nullptr) != 1)
        throw Error ("sha256: OpenSSL EVP_Digest failed");
    return hexOf (digest, length);
}

std::string fileSha256 (const std::string& path)
{
    std::ifstream in (path, std::ios::binary);
    if (! in)
        throw Error (path, "cannot be read");
    std::unique_ptr<EVP_MD_CTX, decltype (&EVP_MD_CTX_free)> ctx (EVP_MD_CTX_new(), EVP_MD_CTX_free);
    if (! ctx || EVP_DigestInit_ex (ctx.get(), EVP_sha256(), nullptr) != 1)
        throw Error ("sha256: OpenSSL could not start a digest");
    std::vector<char> buffer (1 << 16);
    while (in.read (buffer.data(), std::streamsize (buffer.size())) || in.gcount() > 0)
        if (EVP_DigestUpdate (ctx.get(), buffer.data(), std::size_t (in.gcount())) != 1)
            throw Error ("sha256: OpenSSL EVP_DigestUpdate failed");
    if (in.bad())
        throw Error (path, "could not be read to the end");
    unsigned char digest[EVP_MAX_MD_SIZE];
    unsigned int length = 0;
    if (EVP_DigestFinal_ex (ctx.get(), digest, &length) != 1)
        throw Error ("sha256: OpenSSL EVP_DigestFinal_ex failed");
    return hexOf (digest, length);
}

} // namespace ictus
