#include "GltfBinary.h"

#include "ictus/Error.h"

#include <cerrno>
#include <cstring>

namespace ictus::gltfrig
{

FileSink::FileSink (const std::string& path, const std::string& shownPath) : shown (shownPath)
{
    file = std::fopen (path.c_str(), "wb");
    if (file == nullptr)
        throw Error (shown, std::string ("cannot open for writing: ") + std::strerror (errno));
}

FileSink::~FileSink()
{
    if (file != nullptr)
        std::fclose (file);
}

void FileSink::write (const void* data, std::size_t bytes)
{
    if (bytes > 0 && std::fwrite (data, 1, bytes, file) != bytes)
        throw Error (shown, std::string ("write failed: ") + std::strerror (errno));
}

void FileSink::close()
{
    std::FILE* f = file;
    file = nullptr;
    if (std::fclose (f) != 0)
        throw Error (shown, std::string ("write failed on close: ") + std::strerror (errno));
}

std::size_t BufferPlan::add (std::size_t length, std::function<void (FileSink&)> write)
{
    Block block { total, length, std::move (write) };
    blocks.push_back (std::move (block));
    total += (length + 3) / 4 * 4;
    return blocks.back().offset;
}

void BufferPlan::write (FileSink& sink, const std::function<void (double)>& progress) const
{
    static const char zeros[4] = {};
    for (const Block& block : blocks)
    {
        block.write (sink);
        sink.write (zeros, (4 - block.length % 4) % 4);
        if (progress)
            progress (double (block.offset + block.length) / double (total > 0 ? total : 1));
    }
}

void writeGlb (FileSink& sink, const std::string& json, const BufferPlan& plan,
               const std::function<void (double)>& progress)
{
    const std::uint32_t jsonLength = std::uint32_t ((json.size() + 3) / 4 * 4);
    const std::uint32_t binLength = std::uint32_t (plan.size());
    const std::uint32_t header[5] = { 0x46546C67u, 2u, 12u + 8u + jsonLength + 8u + binLength, jsonLength,
                                      0x4E4F534Au };
    sink.write (header, sizeof (header));
    sink.write (json.data(), json.size());
    sink.write ("   ", jsonLength - json.size());
    const std::uint32_t binHeader[2] = { binLength, 0x004E4942u };
    sink.write (binHeader, sizeof (binHeader));
    plan.write (sink, progress);
}

} // namespace ictus::gltfrig
