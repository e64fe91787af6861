#include "models/Checkpoint.h"
#include "core/Sha256.h"
#include "models/Importer.h"

#include "ictus/Error.h"

#include "TestSupport.h"

#include <filesystem>
#include <fstream>

using namespace ictus;

namespace
{
std::string slurp (const std::string& path)
{
    std::ifstream in (path, std::ios::binary);
    return std::string ((std::istreambuf_iterator<char> (in)), {});
}

void spit (const std::string& path, const std::string& bytes)
{
    std::ofstream (path, std::ios::binary) << bytes;
}

/** Loading must fail with an ictus::Error whose message contains the phrase. */
void expectLoadError (const std::string& path, const std::string& phrase, const std::string& kind = {})
{
    try
    {
        loadCheckpoint (path, kind);
        ADD_FAILURE() << "no error for " << phrase;
    }
    catch (const Error& e)
    {
        EXPECT_NE (std::string (e.what()).find (phrase), std::string::npos) << e.what();
    }
}

Checkpoint sample()
{
    torch::manual_seed (12);
    M2SNet net;
    auto c = makeCheckpoint ("m2snet", *net, { { "architecture", "M2SNet" } }, { { "training", { { "step", 42 } } } });
    c.setBlob ("rng", std::string ("\0\1\2binary", 9));
    return c;
}
} // namespace

TEST (Checkpoint, RoundTripKeepsEverythingBitForBit)
{
    const auto dir = test::tempDir ("ckpt-roundtrip");
    auto c = sample();
    saveCheckpoint (dir + "/a.ictus", c);
    EXPECT_EQ (c.contentHash.size(), 64u);
    const auto back = loadCheckpoint (dir + "/a.ictus", "m2snet");
    EXPECT_EQ (back.kind, "m2snet");
    EXPECT_EQ (back.config, c.config);
    EXPECT_EQ (back.metadata, c.metadata);
    EXPECT_EQ (back.metadata["training"]["step"], 42);
    EXPECT_EQ (back.metadata["mel"]["hop_length"], 256);
    EXPECT_EQ (back.contentHash, c.contentHash);
    ASSERT_EQ (back.tensors.size(), c.tensors.size());
    for (size_t i = 0; i < c.tensors.size(); ++i)
    {
        EXPECT_EQ (back.tensors[i].first, c.tensors[i].first);
        EXPECT_EQ (back.tensors[i].second.scalar_type(), c.tensors[i].second.scalar_type());
        EXPECT_TRUE (torch::equal (back.tensors[i].second, c.tensors[i].second)) << c.tensors[i].first;
    }
    EXPECT_EQ (back.blob ("rng"), c.blob ("rng"));
    M2SNet other (true);
    loadModule (*other, back);
    EXPECT_TRUE (torch::equal (other->fuse_layer->named_parameters()["0.weight"], c.tensor ("fuse_layer.0.weight")));
    // Saving the loaded checkpoint again gives the same bytes.
    auto again = back;
    saveCheckpoint (dir + "/b.ictus", again);
    EXPECT_EQ (slurp (dir + "/a.ictus"), slurp (dir + "/b.ictus"));
}

TEST (Checkpoint, OptimizerStateRoundTripsThroughABlob)
{
    auto p = torch::randn ({ 3 }).requires_grad_();
    torch::optim::Adam adam ({ p }, torch::optim::AdamOptions (1e-3));
    p.sum().backward();
    adam.step();
    torch::serialize::OutputArchive out;
    adam.save (out);
    Checkpoint c;
    c.kind = "test";
    c.setBlob ("optimizer", archiveToBlob (out));
    const auto path = test::tempDir ("ckpt-optim") + "/o.ictus";
    saveCheckpoint (path, c);
    torch::serialize::InputArchive in;
    blobToArchive (loadCheckpoint (path).blob ("optimizer"), in);
    torch::optim::Adam restored ({ p }, torch::optim::AdamOptions (1e-3));
    restored.load (in);
    const auto& s1 = static_cast<torch::optim::AdamParamState&> (*adam.state().begin()->second);
    const auto& s2 = static_cast<torch::optim::AdamParamState&> (*restored.state().begin()->second);
    EXPECT_TRUE (torch::equal (s1.exp_avg(), s2.exp_avg()));
    EXPECT_EQ (s1.step(), s2.step());
}

TEST (Checkpoint, BadFilesFailWithClearMessages)
{
    const auto dir = test::tempDir ("ckpt-bad");
    auto c = sample();
    saveCheckpoint (dir + "/good.ictus", c);
    const auto good = slurp (dir + "/good.ictus");

    spit (dir + "/foreign.ictus", "PK\3\4 some zip file, not ours, long enough to have a prologue");
    expectLoadError (dir + "/foreign.ictus", "not an Ictus checkpoint");
    spit (dir + "/tiny.ictus", "ICT");
    expectLoadError (dir + "/tiny.ictus", "not an Ictus checkpoint");
    expectLoadError (dir + "/absent.ictus", "cannot open");

    spit (dir + "/truncated-data.ictus", good.substr (0, good.size() - 100));
    expectLoadError (dir + "/truncated-data.ictus", "truncated checkpoint (data)");
    spit (dir + "/truncated-header.ictus", good.substr (0, 40));
    expectLoadError (dir + "/truncated-header.ictus", "truncated checkpoint (header)");

    auto newer = good;
    newer[8] = char (Checkpoint::formatVersion + 1);
    spit (dir + "/newer.ictus", newer);
    expectLoadError (dir + "/newer.ictus", "newer than this build reads");

    auto flipped = good;
    flipped[good.size() - 10] ^= 0x40;
    spit (dir + "/corrupt.ictus", flipped);
    expectLoadError (dir + "/corrupt.ictus", "content hash mismatch");

    expectLoadError (dir + "/good.ictus", "wrong checkpoint kind", "m2sgan");
}

TEST (Checkpoint, ShapeOrKeyMismatchAgainstAModuleIsAClearError)
{
    const auto path = test::tempDir ("ckpt-shape") + "/s.ictus";
    auto c = sample();
    for (auto& [name, t] : c.tensors)
        if (name == "fuse_layer.0.weight")
            t = torch::zeros ({ 64, 130, 1 });
    saveCheckpoint (path, c);
    M2SNet net;
    try
    {
        loadModule (*net, loadCheckpoint (path));
        FAIL() << "no error";
    }
    catch (const Error& e)
    {
        EXPECT_NE (std::string (e.what()).find ("fuse_layer.0.weight [64, 130, 1] vs [64, 128, 1]"), std::string::npos)
            << e.what();
    }
    MusicEncoder encoder;
    EXPECT_THROW (loadModule (*encoder, loadCheckpoint (path)), Error); // unexpected keys
    EXPECT_NO_THROW (loadModule (*encoder, loadCheckpoint (path), "music_encoder."));
}

TEST (Checkpoint, FailedWriteLeavesThePreviousFileIntact)
{
    const auto dir = test::tempDir ("ckpt-atomic");
    auto c = sample();
    saveCheckpoint (dir + "/m.ictus", c);
    const auto before = slurp (dir + "/m.ictus");
    Checkpoint broken = c;
    broken.tensors.emplace_back ("complex", torch::zeros ({ 2 }, torch::kComplexFloat)); // unsupported dtype
    EXPECT_THROW (saveCheckpoint (dir + "/m.ictus", broken), Error);
    EXPECT_EQ (slurp (dir + "/m.ictus"), before);
    size_t files = 0;
    for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator (dir))
        ++files;
    EXPECT_EQ (files, 1u);
}

TEST (Checkpoint, AuthorsFilesConvertToOurFormatAndBackWithoutChange)
{
    ICTUS_REQUIRE_REFERENCE();
    const auto dir = test::tempDir ("ckpt-convert");
    for (const char* name : { "M2SNet_test_official_pretrained.pt", "M2SGAN_official_pretrained.pt" })
    {
        const auto source = test::referencePath (std::string ("public-weights/") + name);
        const auto target = dir + "/" + name + ".ictus";
        const auto kind = convertReferenceCheckpoint (source, target);
        const auto ours = loadCheckpoint (target, kindName (kind));
        const auto theirs = normaliseReferenceKeys (readTorchArchive (source).tensors);
        ASSERT_EQ (ours.tensors.size(), theirs.size()) << name;
        for (const auto& [key, t] : theirs)
            EXPECT_TRUE (torch::equal (ours.tensor (key), t)) << name << " " << key;
    }
    M2SGanGenerator generator;
    loadModule (*generator, loadCheckpoint (dir + "/M2SGAN_official_pretrained.pt.ictus", "m2sgan"));
    EXPECT_THROW (
        convertReferenceCheckpoint (test::referencePath ("golden/dc_denoiser_2layer_T300.tar"), dir + "/dc.ictus"),
        Error);
    EXPECT_THROW (importM2SGan (test::referencePath ("public-weights/M2SNet_test_official_pretrained.pt")), Error);
}

TEST (Checkpoint, AShapeLargerThanTheFileIsRefusedBeforeAnythingIsAllocated)
{
    // Found by tests/fuzz (CheckpointFuzzer): the tensor was allocated from its header's shape (a terabyte, or a
    // negative dimension) before its size was compared with the data section, and failed with libtorch's error.
    const auto dir = test::tempDir ("ckpt-shape");
    for (const auto& shape : { std::vector<int64_t> { 1 << 20, 1 << 20, 1 << 20 }, std::vector<int64_t> { 4, -1 },
                               std::vector<int64_t> { 3 } })
    {
        const std::string data (16, '\0');
        nlohmann::json header {
            { "format_version", 1 },
            { "kind", "test" },
            { "config", nlohmann::json::object() },
            { "metadata", nlohmann::json::object() },
            { "blobs", nlohmann::json::array() },
            { "tensors",
              { { { "name", "w" }, { "dtype", "float32" }, { "shape", shape }, { "offset", 0 }, { "bytes", 16 } } } },
            { "data_bytes", data.size() }
        };
        header["sha256"] = sha256Hex (header.dump() + data);
        const auto text = header.dump();
        std::string file ("ICTUSCKP\1\0\0\0", 12);
        for (int i = 0; i < 8; ++i)
            file.push_back (char ((text.size() >> (8 * i)) & 0xff));
        spit (dir + "/c.ictus", file + text + data);
        expectLoadError (dir + "/c.ictus", "tensor w");
    }
}
