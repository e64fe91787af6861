// Saving and restoring with the host project: parameters, editor size, model, motion; corrupt state resets.

#include "PluginState.h"
#include "PluginTestSupport.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>

using namespace ictus;
using namespace ictus::test;

namespace
{
float parameter (IctusProcessor& p, const char* id)
{
    return p.parameters().getRawParameterValue (id)->load();
}

Motion someMotion (int frames)
{
    Motion m;
    m.frames = frames;
    for (int i = 0; i < frames * layout::joints * 2; ++i)
        m.xy.push_back (0.5f + 0.001f * float (i % 97));
    return m;
}
} // namespace

TEST (State, RoundTripKeepsParametersEditorSizeModelAndMotion)
{
    auto a = makeProcessor();
    setParameter (*a, "steps", 20);
    setParameter (*a, "guidance", 2.5f);
    setParameter (*a, "seed", 1234);
    setParameter (*a, "smoothing", 0);
    setParameter (*a, "refine", 0);
    a->setEditorSize (800, 600);
    a->worker().setMotion (someMotion (45));
    juce::MemoryBlock saved;
    a->getStateInformation (saved);

    auto b = makeProcessor();
    b->setStateInformation (saved.getData(), int (saved.getSize()));
    EXPECT_TRUE (b->stateMessage().isEmpty()) << b->stateMessage();
    EXPECT_EQ (parameter (*b, "steps"), 20.0f);
    EXPECT_NEAR (parameter (*b, "guidance"), 2.5f, 1.0e-6);
    EXPECT_EQ (parameter (*b, "seed"), 1234.0f);
    EXPECT_EQ (parameter (*b, "smoothing"), 0.0f);
    EXPECT_EQ (parameter (*b, "refine"), 0.0f);
    EXPECT_EQ (b->editorSize(), juce::Rectangle<int> (800, 600));
    EXPECT_EQ (b->worker().motion()->xy, someMotion (45).xy);
    EXPECT_EQ (b->cacheFile(), a->cacheFile()) << "the same instance id names the audio cache";
    PluginState parsed;
    juce::String error;
    ASSERT_TRUE (PluginState::read (saved.getData(), saved.getSize(), parsed, error)) << error;
    EXPECT_EQ (parsed.modelId, juce::String (a->worker().model().id));
}

TEST (State, AProjectSavedBeforeAParameterExistedRestoresItsDefault)
{
    auto a = makeProcessor();
    setParameter (*a, "seed", 77);
    juce::MemoryBlock saved;
    a->getStateInformation (saved);
    PluginState old;
    juce::String error;
    ASSERT_TRUE (PluginState::read (saved.getData(), saved.getSize(), old, error)) << error;
    const auto refine = old.parameters.getChildWithProperty ("id", "refine");
    ASSERT_TRUE (refine.isValid());
    old.parameters.removeChild (refine, nullptr); // as Ictus before session 33 saved it
    const auto written = old.write();

    auto b = makeProcessor();
    setParameter (*b, "refine", 0);
    b->setStateInformation (written.getData(), int (written.getSize()));
    EXPECT_TRUE (b->stateMessage().isEmpty()) << b->stateMessage();
    EXPECT_EQ (parameter (*b, "seed"), 77.0f);
    EXPECT_EQ (parameter (*b, "refine"), 1.0f) << "the default, not what the instance had";
}

TEST (State, CapturedAudioIsKeptInACacheFileAndComesBack)
{
    const auto dir = juce::File (tempDir ("plugin-cache"));
    ScopedEnvironment cacheDir ("ICTUS_CACHE_DIR", dir.getFullPathName());
    juce::MemoryBlock saved;
    juce::File cache;
    {
        FakePlayHead head;
        auto a = playedProcessor (head, 2.0);
        a->writer().drain();
        a->getStateInformation (saved);
        cache = a->cacheFile();
        a->setPlayHead (nullptr);
    } // the destructor writes the cache
    ASSERT_TRUE (cache.existsAsFile());
    EXPECT_LT (saved.getSize(), 200000u) << "audio is not in the state";
    auto b = makeProcessor();
    b->setStateInformation (saved.getData(), int (saved.getSize()));
    EXPECT_EQ (b->timeline().end(), 2 * CaptureTimeline::rate);
}

TEST (State, CorruptTruncatedOrOtherVersionStateResetsWithAMessage)
{
    auto a = makeProcessor();
    a->worker().setMotion (someMotion (30));
    setParameter (*a, "steps", 7);
    juce::MemoryBlock good;
    a->getStateInformation (good);

    std::vector<juce::MemoryBlock> bad;
    bad.emplace_back (good.getData(), good.getSize() / 2); // truncated
    bad.emplace_back (good.getData(), size_t (5));         // a few bytes
    bad.emplace_back();                                    // nothing
    auto flipped = good;
    static_cast<char*> (flipped.getData())[good.getSize() - 10] ^= 0x5a; // one corrupt byte
    bad.push_back (flipped);
    auto version = good;
    static_cast<char*> (version.getData())[4] = 9; // a future version
    bad.push_back (version);
    juce::Random random (42);
    juce::MemoryBlock noise (4096);
    random.fillBitsRandomly (noise.getData(), noise.getSize());
    bad.push_back (noise);
    juce::AudioProcessor::copyXmlToBinary (juce::XmlElement ("OtherPlugin"), good);
    bad.push_back (good); // a plain JUCE XML state

    for (size_t i = 0; i < bad.size(); ++i)
    {
        auto b = makeProcessor();
        setParameter (*b, "steps", 99);
        b->setStateInformation (bad[i].getData(), int (bad[i].getSize()));
        EXPECT_FALSE (b->stateMessage().isEmpty()) << "case " << i;
        EXPECT_EQ (parameter (*b, "steps"), 0.0f) << "case " << i << ": parameters reset to their defaults";
        EXPECT_EQ (b->worker().motion()->frames, 0) << "case " << i;
        std::printf ("[ message  ] case %zu: %s\n", i, b->stateMessage().toRawUTF8());
    }
}

TEST (State, AStateWithTextThatIsNotUtf8IsRefusedWithAMessage)
{
    // Found by tests/fuzz (PluginStateFuzzer): JUCE's strings assume valid UTF-8, and the cache file's name was read
    // past the end of an instance id that ended in the first byte of a three-byte sequence.
    PluginState s;
    s.instanceId = "abcdefghZ";
    auto block = s.write();
    auto* bytes = static_cast<unsigned char*> (block.getData());
    const auto at = std::search (bytes, bytes + block.getSize(), "ghZ", "ghZ" + 3) - bytes;
    ASSERT_LT (size_t (at), block.getSize());
    bytes[at + 2] = 0xe2;
    juce::uint64 h = 14695981039346656037ull; // the header's FNV-1a checksum of the payload, made right again
    for (size_t i = 24; i < block.getSize(); ++i)
        h = (h ^ bytes[i]) * 1099511628211ull;
    for (int i = 0; i < 8; ++i)
        bytes[16 + i] = (unsigned char) (h >> (8 * i));
    PluginState out;
    juce::String error;
    EXPECT_FALSE (PluginState::read (block.getData(), block.getSize(), out, error));
    EXPECT_TRUE (error.contains ("UTF-8")) << error;
    auto b = makeProcessor();
    b->setStateInformation (block.getData(), int (block.getSize()));
    EXPECT_TRUE (b->stateMessage().contains ("UTF-8")) << b->stateMessage();
}

TEST (State, AStateWhoseTreeClaimsMoreChildrenOrBytesThanItHoldsIsRefusedWithAMessage)
{
    // Found by tests/fuzz (PluginStateFuzzer, session 29): JUCE's ValueTree reader allocates a child array of the
    // count it reads before reading the children, and a count near 2^31 overflowed its growth (UBSan).
    const auto wrapped = [] (const juce::MemoryBlock& payload)
    {
        juce::MemoryOutputStream out;
        out.writeInt (0x53544349), out.writeInt (PluginState::currentVersion);
        out.writeInt64 ((juce::int64) payload.getSize());
        juce::uint64 h = 14695981039346656037ull;
        for (size_t i = 0; i < payload.getSize(); ++i)
            h = (h ^ static_cast<const juce::uint8*> (payload.getData())[i]) * 1099511628211ull;
        out.writeInt64 ((juce::int64) h);
        out.write (payload.getData(), payload.getSize());
        return out.getMemoryBlock();
    };
    juce::MemoryOutputStream children, bytes;
    children.writeString ("IctusState"), children.writeCompressedInt (0), children.writeCompressedInt (1868784979);
    bytes.writeString ("IctusState"), bytes.writeCompressedInt (1), bytes.writeString ("motion");
    bytes.writeCompressedInt (2000000000), bytes.writeByte (8); // a binary var of 2 GB in a few bytes
    for (const auto& payload : { children.getMemoryBlock(), bytes.getMemoryBlock() })
    {
        const auto block = wrapped (payload);
        PluginState out;
        juce::String error;
        EXPECT_FALSE (PluginState::read (block.getData(), block.getSize(), out, error));
        EXPECT_TRUE (error.contains ("more data than it holds")) << error;
    }
    PluginState s; // and a real state still reads
    s.motion = someMotion (30);
    const auto good = s.write();
    PluginState back;
    juce::String error;
    EXPECT_TRUE (PluginState::read (good.getData(), good.getSize(), back, error)) << error;
}

TEST (State, TheBeatsTheMotionFollowsComeBackAndInconsistentOnesAreRefused)
{
    PluginState s;
    s.motion = someMotion (60);
    s.beats.seconds = { 0.25, 0.75, 1.25, 1.75 };
    s.beats.indexInBar = { 0, 1, 0, 1 };
    s.beats.beatsPerBar = { 2, 2, 2, 2 };
    const auto good = s.write();
    PluginState back;
    juce::String error;
    ASSERT_TRUE (PluginState::read (good.getData(), good.getSize(), back, error)) << error;
    EXPECT_EQ (back.beats.seconds, s.beats.seconds);
    EXPECT_EQ (back.beats.indexInBar, s.beats.indexInBar);
    EXPECT_EQ (back.beats.beatsPerBar, s.beats.beatsPerBar);

    auto unbarred = s;
    unbarred.beats.indexInBar.clear();
    unbarred.beats.beatsPerBar.clear();
    const auto plain = unbarred.write();
    ASSERT_TRUE (PluginState::read (plain.getData(), plain.getSize(), back, error))
        << "beats without bars are kept: " << error;
    EXPECT_EQ (back.beats.seconds, s.beats.seconds);
    EXPECT_FALSE (back.beats.hasBars());

    for (auto breakIt :
         std::vector<std::function<void (BeatGrid&)>> { [] (BeatGrid& b) { b.seconds[2] = 0.5; },     // not ascending
                                                        [] (BeatGrid& b) { b.indexInBar[1] = 2; },    // beyond its bar
                                                        [] (BeatGrid& b) { b.beatsPerBar[0] = 0; } }) // a bar of none
    {
        auto bad = s;
        breakIt (bad.beats);
        const auto data = bad.write();
        PluginState untouched;
        EXPECT_FALSE (PluginState::read (data.getData(), data.getSize(), untouched, error));
        EXPECT_TRUE (error.contains ("beat")) << error;
        EXPECT_EQ (untouched.motion.frames, 0) << "nothing of a refused state is taken";
    }
}
