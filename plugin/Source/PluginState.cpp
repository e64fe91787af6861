#include "PluginState.h"

#include <cstring>

namespace ictus
{

static constexpr juce::uint32 stateMagic = 0x53544349; // "ICTS"
static constexpr size_t headerBytes = 4 + 4 + 8 + 8;

static juce::uint64 fnv1a (const void* data, size_t size)
{
    juce::uint64 h = 14695981039346656037ull;
    auto* p = static_cast<const juce::uint8*> (data);
    for (size_t i = 0; i < size; ++i)
        h = (h ^ p[i]) * 1099511628211ull;
    return h;
}

/** Whether a count or size JUCE is about to allocate for is no larger than the bytes left to read. */
static bool fitsIn (int count, juce::MemoryInputStream& in)
{
    return count >= 0 && count <= in.getNumBytesRemaining();
}

/** Whether the var juce::var::readFromStream would read next claims no more than the bytes left: JUCE allocates what
    a size or count says before reading it (found by tests/fuzz: a child count near 2^31 overflowed its array's
    growth). Reads the var as JUCE does. */
static bool plausibleVar (juce::MemoryInputStream& in, int depth)
{
    const int numBytes = in.readCompressedInt();
    if (! fitsIn (numBytes, in) || depth > 32)
        return false;
    if (numBytes == 0)
        return true;
    switch (in.readByte())
    {
        case 1:
            in.skipNextBytes (4);
            return true; // int
        case 2:
        case 3:
            return true; // bools
        case 4:
        case 6:
            in.skipNextBytes (8);
            return true; // double, int64
        case 7:          // array
        {
            const int count = in.readCompressedInt();
            if (! fitsIn (count, in))
                return false;
            for (int i = 0; i < count; ++i)
                if (! plausibleVar (in, depth + 1))
                    return false;
            return true;
        }
        default:
            in.skipNextBytes (numBytes - 1);
            return true; // string, binary, other
    }
}

/** Whether the tree juce::ValueTree::readFromStream would read next has plausible counts and sizes throughout. */
static bool plausibleTree (juce::MemoryInputStream& in, int depth)
{
    if (depth > 32)
        return false;
    if (in.readString().isEmpty())
        return true; // JUCE reads no further (an invalid tree; at the top the caller refuses it)
    const int numProps = in.readCompressedInt();
    if (! fitsIn (numProps, in))
        return false;
    for (int i = 0; i < numProps; ++i)
        if (in.readString().isEmpty() || ! plausibleVar (in, depth))
            return false;
    const int numChildren = in.readCompressedInt();
    if (! fitsIn (numChildren, in))
        return false;
    for (int i = 0; i < numChildren; ++i)
        if (! plausibleTree (in, depth + 1))
            return false;
    return true;
}

static juce::ValueTree toTree (const PluginState& s)
{
    juce::ValueTree tree ("IctusState");
    tree.setProperty ("editorWidth", s.editorWidth, nullptr);
    tree.setProperty ("editorHeight", s.editorHeight, nullptr);
    tree.setProperty ("modelId", s.modelId, nullptr);
    tree.setProperty ("modelHash", s.modelHash, nullptr);
    tree.setProperty ("modelPath", s.modelPath, nullptr);
    tree.setProperty ("instanceId", s.instanceId, nullptr);
    tree.setProperty ("motionFrames", s.motion.frames, nullptr);
    tree.setProperty ("motion", juce::var (juce::MemoryBlock (s.motion.xy.data(), s.motion.xy.size() * sizeof (float))),
                      nullptr);
    if (! s.beats.seconds.empty())
    {
        tree.setProperty (
            "beatSeconds",
            juce::var (juce::MemoryBlock (s.beats.seconds.data(), s.beats.seconds.size() * sizeof (double))), nullptr);
        if (s.beats.hasBars())
        {
            tree.setProperty (
                "beatIndexInBar",
                juce::var (juce::MemoryBlock (s.beats.indexInBar.data(), s.beats.indexInBar.size() * sizeof (int))),
                nullptr);
            tree.setProperty (
                "beatsPerBar",
                juce::var (juce::MemoryBlock (s.beats.beatsPerBar.data(), s.beats.beatsPerBar.size() * sizeof (int))),
                nullptr);
        }
    }
    if (s.parameters.isValid())
        tree.addChild (s.parameters.createCopy(), -1, nullptr);
    return tree;
}

juce::MemoryBlock PluginState::write() const
{
    juce::MemoryOutputStream payload;
    toTree (*this).writeToStream (payload);
    juce::MemoryOutputStream out;
    out.writeInt ((int) stateMagic);
    out.writeInt (currentVersion);
    out.writeInt64 ((juce::int64) payload.getDataSize());
    out.writeInt64 ((juce::int64) fnv1a (payload.getData(), payload.getDataSize()));
    out.write (payload.getData(), payload.getDataSize());
    return out.getMemoryBlock();
}

static bool fail (juce::String& error, const juce::String& why)
{
    error = "The saved plugin state was not restored (" + why + "); starting fresh.";
    return false;
}

static bool readMotion (const juce::ValueTree& tree, Motion& motion, juce::String& error)
{
    const int frames = tree.getProperty ("motionFrames", 0);
    const auto* block = tree.getProperty ("motion").getBinaryData();
    const size_t expected = size_t (std::max (frames, 0)) * layout::joints * 2 * sizeof (float);
    if (frames < 0 || (frames > 0 && (block == nullptr || block->getSize() != expected)))
        return fail (error, "the motion is " + juce::String (block != nullptr ? (juce::int64) block->getSize() : 0)
                                + " bytes, expected " + juce::String ((juce::int64) expected));
    motion.frames = frames;
    motion.xy.assign (size_t (frames) * layout::joints * 2, 0.0f);
    if (frames > 0)
        std::memcpy (motion.xy.data(), block->getData(), expected);
    for (float v : motion.xy)
        if (! std::isfinite (v))
            return fail (error, "the motion holds a non-finite coordinate");
    return true;
}

/** One binary property as values of T: false when present but not a whole number of them. */
template<typename T>
static bool readValues (const juce::ValueTree& tree, const char* name, std::vector<T>& values)
{
    values.clear();
    const auto* block = tree.getProperty (name).getBinaryData();
    if (block == nullptr)
        return ! tree.hasProperty (name);
    if (block->getSize() % sizeof (T) != 0)
        return false;
    values.resize (block->getSize() / sizeof (T));
    std::memcpy (values.data(), block->getData(), block->getSize());
    return true;
}

static bool readBeats (const juce::ValueTree& tree, BeatGrid& beats, juce::String& error)
{
    if (! readValues (tree, "beatSeconds", beats.seconds) || ! readValues (tree, "beatIndexInBar", beats.indexInBar)
        || ! readValues (tree, "beatsPerBar", beats.beatsPerBar))
        return fail (error, "the beats are not whole numbers of values");
    for (size_t i = 0; i < beats.seconds.size(); ++i)
        if (! std::isfinite (beats.seconds[i]) || beats.seconds[i] < 0.0
            || (i > 0 && beats.seconds[i] <= beats.seconds[i - 1]))
            return fail (error, "the beat times are not ascending seconds");
    if (beats.indexInBar.empty() && beats.beatsPerBar.empty())
        return true;
    if (! beats.hasBars())
        return fail (error, "the beats' places in the bar do not match the beats");
    for (size_t i = 0; i < beats.seconds.size(); ++i)
        if (beats.beatsPerBar[i] < 1 || beats.beatsPerBar[i] > 64 || beats.indexInBar[i] < 0
            || beats.indexInBar[i] >= beats.beatsPerBar[i])
            return fail (error, "a beat's place in the bar is out of range");
    return true;
}

/** Whether every text in the tree (type names, property names and string values, all children) is valid UTF-8: JUCE's
    strings assume it, and decoding a malformed one reads past its end (tests/fuzz, PluginStateFuzzer). */
static bool allTextIsValid (const juce::ValueTree& tree)
{
    const auto valid = [] (const juce::String& text)
    {
        return juce::CharPointer_UTF8::isValidString (text.getCharPointer().getAddress(),
                                                      (int) std::strlen (text.toRawUTF8()));
    };
    if (! valid (tree.getType().toString()))
        return false;
    for (int i = 0; i < tree.getNumProperties(); ++i)
    {
        const auto name = tree.getPropertyName (i);
        const auto& value = tree.getProperty (name);
        if (! valid (name.toString()) || (value.isString() && ! valid (value.toString())))
            return false;
    }
    for (const auto& child : tree)
        if (! allTextIsValid (child))
            return false;
    return true;
}

bool PluginState::read (const void* data, size_t size, PluginState& out, juce::String& error)
{
    if (data == nullptr || size < headerBytes)
        return fail (error, "only " + juce::String ((juce::int64) size) + " bytes");
    juce::MemoryInputStream in (data, size, false);
    if ((juce::uint32) in.readInt() != stateMagic)
        return fail (error, "not an Ictus state");
    const int version = in.readInt();
    if (version != currentVersion)
        return fail (error, "state version " + juce::String (version) + ", this plugin reads version "
                                + juce::String (currentVersion));
    const auto payloadSize = (juce::uint64) in.readInt64();
    const auto checksum = (juce::uint64) in.readInt64();
    if (payloadSize > size - headerBytes) // hosts and wrappers may append their own data after ours
        return fail (error, "truncated: " + juce::String ((juce::int64) (size - headerBytes)) + " of "
                                + juce::String ((juce::int64) payloadSize) + " bytes");
    const auto* payload = static_cast<const char*> (data) + headerBytes;
    if (fnv1a (payload, payloadSize) != checksum)
        return fail (error, "checksum mismatch: the data is corrupt");
    juce::MemoryInputStream treeBytes (payload, (size_t) payloadSize, false);
    if (! plausibleTree (treeBytes, 0))
        return fail (error, "its tree claims more data than it holds");
    auto tree = juce::ValueTree::readFromData (payload, payloadSize);
    if (! tree.hasType ("IctusState"))
        return fail (error, "no IctusState tree");
    if (! allTextIsValid (tree))
        return fail (error, "a text in it is not valid UTF-8");
    PluginState s;
    if (! readMotion (tree, s.motion, error) || ! readBeats (tree, s.beats, error))
        return false;
    s.editorWidth = tree.getProperty ("editorWidth", 0);
    s.editorHeight = tree.getProperty ("editorHeight", 0);
    s.modelId = tree["modelId"].toString();
    s.modelHash = tree["modelHash"].toString();
    s.modelPath = tree["modelPath"].toString();
    s.instanceId = tree["instanceId"].toString();
    s.parameters = tree.getChild (0).createCopy();
    out = std::move (s);
    return true;
}

} // namespace ictus
