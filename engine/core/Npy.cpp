#include "core/Npy.h"

#include "core/AtomicFile.h"
#include "ictus/Error.h"

#include <algorithm>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <sys/mman.h>
#include <sys/stat.h>
#include <tuple>
#include <unistd.h>

namespace ictus
{

namespace
{
const char magic[] = "\x93NUMPY";

std::size_t elementSize (NpyType type)
{
    return type == NpyType::float32 ? 4 : 8;
}

const char* descrOf (NpyType type)
{
    switch (type)
    {
        case NpyType::float32:
            return "<f4";
        case NpyType::float64:
            return "<f8";
        case NpyType::int64:
            return "<i8";
    }
    return "";
}

std::string valueOf (const std::string& dict, const std::string& key, const std::string& path)
{
    const auto at = dict.find ("'" + key + "'");
    const auto colon = at == std::string::npos ? at : dict.find (':', at);
    const auto start = colon == std::string::npos ? colon : dict.find_first_not_of (" ", colon + 1);
    if (start == std::string::npos)
        throw Error (path, "not a valid .npy header: no '" + key + "' entry");
    if (dict[start] == '(')
    {
        const auto close = dict.find (')', start);
        if (close == std::string::npos)
            throw Error (path, "not a valid .npy header: the '" + key + "' tuple is not closed");
        return dict.substr (start, close - start + 1);
    }
    return dict.substr (start, dict.find_first_of (",}", start) - start);
}

NpyType parseDescr (std::string descr, const std::string& path)
{
    if (descr.size() >= 2 && (descr.front() == '\'' || descr.front() == '"'))
        descr = descr.substr (1, descr.size() - 2);
    if (descr == "<f4")
        return NpyType::float32;
    if (descr == "<f8")
        return NpyType::float64;
    if (descr == "<i8")
        return NpyType::int64;
    throw Error (path, "unsupported .npy element type", "<f4, <f8 or <i8 (little-endian)", descr);
}

/** The most elements an .npy array may have here (2^40, 4 TB of float32): a bound that keeps every size sum exact. */
constexpr int64_t maxElements = int64_t (1) << 40;

std::vector<int64_t> parseShape (const std::string& text, const std::string& path)
{
    if (text.empty() || text.front() != '(' || text.back() != ')')
        throw Error (path, "not a valid .npy header: bad shape " + text);
    std::vector<int64_t> shape;
    int64_t elements = 1;
    for (std::size_t pos = 1; (pos = text.find_first_not_of (" ,", pos)) < text.size() - 1;)
    {
        int64_t v = 0;
        const auto first = pos;
        for (; pos < text.size() && text[pos] >= '0' && text[pos] <= '9'; ++pos)
        {
            v = v * 10 + (text[pos] - '0');
            if (v > maxElements)
                throw Error (path, "not a valid .npy header: a dimension over " + std::to_string (maxElements) + " in "
                                       + text);
        }
        if (pos == first || (text[pos] != ',' && text[pos] != ' ' && text[pos] != ')'))
            throw Error (path, "not a valid .npy header: bad shape " + text);
        if (v > 0 && elements > maxElements / v)
            throw Error (path,
                         "not a valid .npy header: more than " + std::to_string (maxElements) + " elements in " + text);
        elements *= v;
        shape.push_back (v);
    }
    return shape;
}

NpyHeader parseHeader (const std::string& path, const unsigned char* bytes, std::size_t size)
{
    if (size < 10 || std::memcmp (bytes, magic, 6) != 0)
        throw Error (path, "not an .npy file (bad magic)");
    const int major = bytes[6];
    std::size_t headerLen = 0, prefix = 0;
    if (major == 1)
        headerLen = bytes[8] | (bytes[9] << 8), prefix = 10;
    else if (major == 2 || major == 3)
    {
        if (size < 12)
            throw Error (path, "truncated .npy header");
        headerLen = bytes[8] | (bytes[9] << 8) | (bytes[10] << 16) | (std::size_t (bytes[11]) << 24);
        prefix = 12;
    }
    else
        throw Error (path, "unsupported .npy format version", "1, 2 or 3", std::to_string (major));
    if (prefix + headerLen > size)
        throw Error (path, "truncated .npy header");
    const std::string dict (reinterpret_cast<const char*> (bytes + prefix), headerLen);
    if (valueOf (dict, "fortran_order", path).find ("False") == std::string::npos)
        throw Error (path, "Fortran-order .npy arrays are not supported", "C order", "Fortran order");
    NpyHeader h;
    h.type = parseDescr (valueOf (dict, "descr", path), path);
    h.shape = parseShape (valueOf (dict, "shape", path), path);
    h.dataOffset = prefix + headerLen;
    return h;
}

void checkDataSize (const NpyHeader& h, std::size_t fileSize, const std::string& path)
{
    const auto needed =
        h.dataOffset + std::size_t (h.numElements()) * elementSize (h.type); // exact: parseShape bounds it
    if (fileSize < needed)
        throw Error (path, "truncated .npy data", std::to_string (needed) + " bytes",
                     std::to_string (fileSize) + " bytes");
}

std::vector<unsigned char> readAll (const std::string& path)
{
    std::ifstream in (path, std::ios::binary);
    if (! in)
        throw Error (path, "cannot open file");
    return std::vector<unsigned char> ((std::istreambuf_iterator<char> (in)), std::istreambuf_iterator<char>());
}

template<typename T>
void writeTyped (const std::string& path, const T* data, const std::vector<int64_t>& shape, NpyType type)
{
    std::string shapeText = "(";
    for (std::size_t i = 0; i < shape.size(); ++i)
        shapeText += std::to_string (shape[i]) + (shape.size() == 1 ? "," : (i + 1 < shape.size() ? ", " : ""));
    shapeText += ")";
    std::string dict =
        "{'descr': '" + std::string (descrOf (type)) + "', 'fortran_order': False, 'shape': " + shapeText + ", }";
    const std::size_t unpadded = 10 + dict.size() + 1;
    dict.append ((64 - unpadded % 64) % 64, ' ');
    dict += '\n';
    int64_t count = 1;
    for (auto d : shape)
        count *= d;
    writeFileAtomically (path,
                         [&] (const std::string& temp)
                         {
                             std::ofstream out (temp, std::ios::binary);
                             const unsigned char version[2] = { 1, 0 };
                             const unsigned char len[2] = { static_cast<unsigned char> (dict.size() & 0xff),
                                                            static_cast<unsigned char> (dict.size() >> 8) };
                             out.write (magic, 6);
                             out.write (reinterpret_cast<const char*> (version), 2);
                             out.write (reinterpret_cast<const char*> (len), 2);
                             out << dict;
                             out.write (reinterpret_cast<const char*> (data), std::streamsize (count * sizeof (T)));
                             if (! out.flush())
                                 throw Error (path, "cannot write file (disk full or not writable?)");
                         });
}

template<typename Out>
std::vector<Out> convert (const void* data, NpyType type, int64_t n)
{
    std::vector<Out> out (static_cast<std::size_t> (n));
    for (int64_t i = 0; i < n; ++i)
    {
        if (type == NpyType::float32)
            out[i] = Out (static_cast<const float*> (data)[i]);
        else if (type == NpyType::float64)
            out[i] = Out (static_cast<const double*> (data)[i]);
        else
            out[i] = Out (static_cast<const int64_t*> (data)[i]);
    }
    return out;
}
} // namespace

int64_t NpyHeader::numElements() const
{
    int64_t n = 1;
    for (auto d : shape)
        n *= d;
    return n;
}

std::vector<float> NpyArray::toFloats() const
{
    return convert<float> (bytes, header.type, numElements());
}

std::vector<double> NpyArray::toDoubles() const
{
    return convert<double> (bytes, header.type, numElements());
}

std::string NpyArray::shapeText() const
{
    return shapeToString (header.shape);
}

std::string shapeToString (const std::vector<int64_t>& shape)
{
    std::string s = "(";
    for (std::size_t i = 0; i < shape.size(); ++i)
        s += (i ? ", " : "") + std::to_string (shape[i]);
    return s + ")";
}

NpyHeader readNpyHeader (const std::string& path)
{
    std::ifstream in (path, std::ios::binary);
    if (! in)
        throw Error (path, "cannot open file");
    // Read the fixed prefix first, then exactly the header it announces (no large reads per file).
    std::vector<unsigned char> head (12, 0);
    in.read (reinterpret_cast<char*> (head.data()), 12);
    std::size_t got = static_cast<std::size_t> (in.gcount());
    if (got >= 10 && std::memcmp (head.data(), magic, 6) == 0)
    {
        const bool v1 = head[6] == 1;
        const std::size_t len =
            v1 ? std::size_t (head[8] | (head[9] << 8))
               : std::size_t (head[8] | (head[9] << 8) | (head[10] << 16) | (std::size_t (head[11]) << 24));
        const std::size_t total = (v1 ? 10 : 12) + std::min<std::size_t> (len, std::size_t (1) << 20);
        head.resize (total);
        if (total > 12)
        {
            in.read (reinterpret_cast<char*> (head.data()) + 12, std::streamsize (total - 12));
            got = 12 + static_cast<std::size_t> (in.gcount());
        }
    }
    auto h = parseHeader (path, head.data(), got);
    in.clear();
    in.seekg (0, std::ios::end);
    checkDataSize (h, static_cast<std::size_t> (in.tellg()), path);
    return h;
}

/** The data of an array whose header length leaves it unaligned for its elements (numpy pads headers so that this
    never happens, other writers need not), copied to aligned memory; otherwise the storage as it is. */
static std::pair<std::shared_ptr<const void>, const void*>
alignedData (std::shared_ptr<const void> storage, const unsigned char* data, const NpyHeader& header)
{
    if (reinterpret_cast<std::uintptr_t> (data) % elementSize (header.type) == 0)
        return { std::move (storage), data };
    const auto bytes = std::size_t (header.numElements()) * elementSize (header.type);
    auto copy = std::make_shared<std::vector<std::uint64_t>> ((bytes + 7) / 8);
    if (bytes > 0)
        std::memcpy (copy->data(), data, bytes);
    return { std::shared_ptr<const void> (copy, copy->data()), copy->data() };
}

NpyArray readNpy (const std::string& path, bool memoryMap)
{
    NpyArray array;
    if (! memoryMap)
    {
        auto buffer = std::make_shared<std::vector<unsigned char>> (readAll (path));
        array.header = parseHeader (path, buffer->data(), buffer->size());
        checkDataSize (array.header, buffer->size(), path);
        std::tie (array.storage, array.bytes) = alignedData (std::shared_ptr<const void> (buffer, buffer->data()),
                                                             buffer->data() + array.header.dataOffset, array.header);
        return array;
    }
    const int fd = ::open (path.c_str(), O_RDONLY);
    if (fd < 0)
        throw Error (path, std::string ("cannot open file: ") + std::strerror (errno));
    struct stat st
    {
    };
    ::fstat (fd, &st);
    const auto size = static_cast<std::size_t> (st.st_size);
    void* mapped = size > 0 ? ::mmap (nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0) : MAP_FAILED;
    ::close (fd);
    if (mapped == MAP_FAILED)
        throw Error (path, size == 0 ? "empty file, not an .npy array" : "cannot memory-map file");
    std::shared_ptr<const void> mapping (mapped, [size] (const void* p) { ::munmap (const_cast<void*> (p), size); });
    array.header = parseHeader (path, static_cast<const unsigned char*> (mapped), size);
    checkDataSize (array.header, size, path);
    std::tie (array.storage, array.bytes) =
        alignedData (mapping, static_cast<const unsigned char*> (mapped) + array.header.dataOffset, array.header);
    return array;
}

void writeNpy (const std::string& path, const float* data, const std::vector<int64_t>& shape)
{
    writeTyped (path, data, shape, NpyType::float32);
}

void writeNpy (const std::string& path, const double* data, const std::vector<int64_t>& shape)
{
    writeTyped (path, data, shape, NpyType::float64);
}

void writeNpy (const std::string& path, const int64_t* data, const std::vector<int64_t>& shape)
{
    writeTyped (path, data, shape, NpyType::int64);
}

} // namespace ictus
