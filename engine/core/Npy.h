#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace ictus
{

/** The element types Ictus reads and writes in .npy files (little-endian only). */
enum class NpyType
{
    float32,
    float64,
    int64
};

/** What an .npy header says: element type, shape and where the data starts. */
struct NpyHeader
{
    NpyType type = NpyType::float32;
    std::vector<int64_t> shape;
    std::size_t dataOffset = 0;

    /** The number of elements (the product of the shape; 1 for a scalar). */
    int64_t numElements() const;
};

/** An .npy array: its header and read-only access to its data, owned or memory-mapped. */
class NpyArray
{
public:
    NpyArray() = default;

    /** The element type. */
    NpyType type() const { return header.type; }

    /** The shape, outermost first (C order). */
    const std::vector<int64_t>& shape() const { return header.shape; }

    /** The number of elements. */
    int64_t numElements() const { return header.numElements(); }

    /** The raw little-endian elements. */
    const void* data() const { return bytes; }

    /** The elements converted to float (any stored type). */
    std::vector<float> toFloats() const;

    /** The elements converted to double (any stored type). */
    std::vector<double> toDoubles() const;

    /** The shape as text, for messages: "(5400, 128)". */
    std::string shapeText() const;

private:
    friend NpyArray readNpy (const std::string&, bool);
    NpyHeader header;
    std::shared_ptr<const void> storage;
    const void* bytes = nullptr;
};

/** Reads only the header of an .npy file (cheap; used to check shapes without loading data). */
NpyHeader readNpyHeader (const std::string& path);

/** Reads an .npy file (versions 1, 2 and 3); memory-maps it unless told not to. Throws ictus::Error with the path. */
NpyArray readNpy (const std::string& path, bool memoryMap = true);

/** Writes a float32 .npy file atomically. */
void writeNpy (const std::string& path, const float* data, const std::vector<int64_t>& shape);

/** Writes a float64 .npy file atomically. */
void writeNpy (const std::string& path, const double* data, const std::vector<int64_t>& shape);

/** Writes an int64 .npy file atomically. */
void writeNpy (const std::string& path, const int64_t* data, const std::vector<int64_t>& shape);

/** Formats a shape as "(a, b, c)". */
std::string shapeToString (const std::vector<int64_t>& shape);

} // namespace ictus
