#include "ictus/Error.h"
#include "core/Npy.h"
#include "core/NpyTensor.h"
#include "TestSupport.h"

#include <torch/torch.h>

#include <fstream>

using namespace ictus;

namespace
{
void writeBytes (const std::string& path, const std::string& bytes)
{
    std::ofstream (path, std::ios::binary) << bytes;
}

std::string header (const std::string& dict, int version = 1)
{
    std::string h = "\x93NUMPY";
    h += char (version);
    h += char (0);
    std::string padded = dict;
    const std::size_t pre = version == 1 ? 10 : 12;
    while ((pre + padded.size() + 1) % 64)
        padded += ' ';
    padded += '\n';
    const auto n = padded.size();
    h += char (n & 0xff);
    h += char ((n >> 8) & 0xff);
    if (version != 1)
        h += std::string (2, '\0');
    return h + padded;
}
} // namespace

TEST (Npy, Float32RoundTripKeepsShapeAndValues)
{
    const auto path = test::tempDir ("npy") + "/a.npy";
    std::vector<float> values (2 * 3 * 4);
    for (std::size_t i = 0; i < values.size(); ++i)
        values[i] = float (i) * 0.5f - 3.0f;
    writeNpy (path, values.data(), { 2, 3, 4 });
    for (bool mapped : { true, false })
    {
        auto a = readNpy (path, mapped);
        EXPECT_EQ (a.type(), NpyType::float32);
        EXPECT_EQ (a.shape(), (std::vector<int64_t> { 2, 3, 4 }));
        EXPECT_EQ (a.toFloats(), values);
    }
}

TEST (Npy, Float64AndInt64RoundTrip)
{
    const auto dir = test::tempDir ("npy64");
    std::vector<double> d { 1.5, -2.25, 1e300 };
    std::vector<int64_t> i { -1, 0, int64_t (1) << 40 };
    writeNpy (dir + "/d.npy", d.data(), { 3 });
    writeNpy (dir + "/i.npy", i.data(), { 3, 1 });
    EXPECT_EQ (readNpy (dir + "/d.npy").toDoubles(), d);
    auto ia = readNpy (dir + "/i.npy");
    EXPECT_EQ (ia.type(), NpyType::int64);
    EXPECT_EQ (
        std::vector<int64_t> (static_cast<const int64_t*> (ia.data()), static_cast<const int64_t*> (ia.data()) + 3), i);
}

TEST (Npy, ReadsVersion2Headers)
{
    const auto path = test::tempDir ("npyv2") + "/v2.npy";
    float v[2] = { 7.0f, 8.0f };
    writeBytes (path, header ("{'descr': '<f4', 'fortran_order': False, 'shape': (2,), }", 2)
                          + std::string (reinterpret_cast<char*> (v), 8));
    EXPECT_EQ (readNpy (path).toFloats(), (std::vector<float> { 7.0f, 8.0f }));
}

TEST (Npy, TensorRoundTrip)
{
    const auto path = test::tempDir ("npyt") + "/t.npy";
    auto t = torch::randn ({ 5, 13, 2 });
    writeNpyTensor (path, t);
    EXPECT_TRUE (torch::equal (readNpyTensor (path), t));
}

TEST (Npy, RejectsBigEndianFortranTruncatedAndNonNpyWithPath)
{
    const auto dir = test::tempDir ("npybad");
    writeBytes (dir + "/be.npy", header ("{'descr': '>f4', 'fortran_order': False, 'shape': (1,), }") + "abcd");
    writeBytes (dir + "/f.npy", header ("{'descr': '<f4', 'fortran_order': True, 'shape': (1,), }") + "abcd");
    writeBytes (dir + "/short.npy", header ("{'descr': '<f4', 'fortran_order': False, 'shape': (10,), }") + "abcd");
    writeBytes (dir + "/text.npy", "hello, this is not numpy");
    writeBytes (dir + "/empty.npy", "");
    for (auto name : { "be", "f", "short", "text", "empty", "missing" })
    {
        const auto path = dir + "/" + name + ".npy";
        try
        {
            readNpy (path);
            FAIL() << "no error for " << name;
        }
        catch (const Error& e)
        {
            EXPECT_NE (std::string (e.what()).find (path), std::string::npos) << e.what();
        }
        EXPECT_THROW (readNpyHeader (path), Error) << name;
    }
}

TEST (Npy, RejectsUnsupportedLittleEndianTypeAndReadsVersion3)
{
    const auto dir = test::tempDir ("npyi4");
    writeBytes (dir + "/i4.npy", header ("{'descr': '<i4', 'fortran_order': False, 'shape': (1,), }") + "abcd");
    EXPECT_THROW (readNpy (dir + "/i4.npy"), Error);
    float v = 3.5f;
    writeBytes (dir + "/v3.npy", header ("{'descr': '<f4', 'fortran_order': False, 'shape': (1,), }", 3)
                                     + std::string (reinterpret_cast<char*> (&v), 4));
    EXPECT_EQ (readNpy (dir + "/v3.npy").toFloats(), (std::vector<float> { 3.5f }));
    EXPECT_EQ (readNpyHeader (dir + "/v3.npy").shape, (std::vector<int64_t> { 1 }));
}

TEST (Npy, RejectsMalformedShapesAndSizesThatOverflowWithPath)
{
    // Found by tests/fuzz (NpyFuzzer): a shape with text or an unclosed tuple threw std::invalid_argument from stoll.
    const auto dir = test::tempDir ("npyshape");
    const char* shapes[] = { "(11,  \n", "(x,)", "(3, -1)", "(2,3", "(4611686018427387904, 4)", "(1099511627776, 2)" };
    for (std::size_t i = 0; i < std::size (shapes); ++i)
    {
        const auto path = dir + "/s" + std::to_string (i) + ".npy";
        writeBytes (path,
                    header (std::string ("{'descr': '<f4', 'fortran_order': False, 'shape': ") + shapes[i] + ", }")
                        + "abcd");
        try
        {
            readNpy (path);
            FAIL() << "no error for shape " << shapes[i];
        }
        catch (const Error& e)
        {
            EXPECT_NE (std::string (e.what()).find (path), std::string::npos) << e.what();
        }
    }
}
