#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

/** Streaming the glTF binary buffer to disk (internal to the glTF exporter). */
namespace ictus::gltfrig
{

/** A FILE* that throws ictus::Error naming the file when a write fails. */
class FileSink
{
public:
    /** Opens the file for writing; throws when it cannot. */
    FileSink (const std::string& path, const std::string& shownPath);
    ~FileSink();

    /** Writes bytes; throws on failure. */
    void write (const void* data, std::size_t bytes);

    /** Flushes and closes; throws on failure. */
    void close();

private:
    std::FILE* file = nullptr;
    std::string shown;
};

/** One region of the buffer: its length in bytes and how to write it. */
struct Block
{
    std::size_t offset = 0;
    std::size_t length = 0;
    std::function<void (FileSink&)> write;
};

/** The buffer's layout, decided before anything is written, so the JSON can be written first (GLB). */
class BufferPlan
{
public:
    /** Adds a block (its length rounded up to 4 bytes with zero padding); returns its offset. */
    std::size_t add (std::size_t length, std::function<void (FileSink&)> write);

    /** Adds a block holding a copy of a small vector. */
    template<typename T>
    std::size_t addCopy (const std::vector<T>& values)
    {
        return add (values.size() * sizeof (T),
                    [values] (FileSink& sink) { sink.write (values.data(), values.size() * sizeof (T)); });
    }

    /** The total length, a multiple of 4. */
    std::size_t size() const { return total; }

    /** Writes every block in order, calling progress with the fraction of bytes written after each. */
    void write (FileSink& sink, const std::function<void (double)>& progress) const;

private:
    std::vector<Block> blocks;
    std::size_t total = 0;
};

/** Writes a GLB container: header, JSON chunk (space padded), BIN chunk streamed from the plan. */
void writeGlb (FileSink& sink, const std::string& json, const BufferPlan& plan,
               const std::function<void (double)>& progress);

} // namespace ictus::gltfrig
