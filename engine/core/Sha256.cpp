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
using DigestContext = std::unique_ptr<EVP_MD_CTX, decltype (&EVP_MD_CTX_free)>;

std::string hexOf (const unsigned char* digest, unsigned int length)
{
    static const char* hex = "0123456789abcdef";
    std::string out;
    for (unsigned int i = 0; i < length; ++i)
        out += { hex[digest[i] >> 4], hex[digest[i] & 15] };
    return out;
}

/** Feeds the digest whatever `next` gives (a block and its size; 0 at the end) and returns it in hex. */
template<typename Next>
std::string digestOf (Next&& next)
{
    DigestContext ctx (EVP_MD_CTX_new(), EVP_MD_CTX_free);
    if (! ctx || EVP_DigestInit_ex (ctx.get(), EVP_sha256(), nullptr) != 1)
        throw Error ("sha256: OpenSSL could not start a digest");
    const char* block = nullptr;
    for (std::size_t n; (n = next (block)) > 0;)
        if (EVP_DigestUpdate (ctx.get(), block, n) != 1)
            throw Error ("sha256: OpenSSL EVP_DigestUpdate failed");
    unsigned char digest[EVP_MAX_MD_SIZE];
    unsigned int length = 0;
    if (EVP_DigestFinal_ex (ctx.get(), digest, &length) != 1)
        throw Error ("sha256: OpenSSL EVP_DigestFinal_ex failed");
    return hexOf (digest, length);
}
} // namespace

std::string sha256Hex (const std::string& bytes)
{
    bool given = false;
    return digestOf (
        [&] (const char*& block) -> std::size_t
        {
            if (given || bytes.empty())
                return 0;
            given = true, block = bytes.data();
            return bytes.size();
        });
}

std::string fileSha256 (const std::string& path)
{
    std::ifstream in (path, std::ios::binary);
    if (! in)
        throw Error (path, "cannot be read");
    std::vector<char> buffer (1 << 16);
    auto hash = digestOf (
        [&] (const char*& block) -> std::size_t
        {
            in.read (buffer.data(), std::streamsize (buffer.size()));
            block = buffer.data();
            return std::size_t (in.gcount());
        });
    if (in.bad())
        throw Error (path, "could not be read to the end");
    return hash;
}

} // namespace ictus
