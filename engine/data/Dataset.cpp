#include "data/Dataset.h"

#include "core/Format.h"
#include "ictus/Error.h"
#include "core/Npy.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <filesystem>
#include <fstream>
#include <sys/mman.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace ictus
{

namespace
{
constexpr int motionValues = layout::joints * layout::coords;

bool isNumber (const std::string& s)
{
    return ! s.empty() && s.size() < 19
           && std::all_of (s.begin(), s.end(), [] (char c) { return c >= '0' && c <= '9'; });
}

bool folderOrder (const std::string& a, const std::string& b)
{
    if (isNumber (a) && isNumber (b))
        return std::stoll (a) != std::stoll (b) ? std::stoll (a) < std::stoll (b) : a < b;
    if (isNumber (a) != isNumber (b))
        return isNumber (a);
    return a < b;
}

std::string typeName (NpyType t)
{
    return t == NpyType::float32 ? "float32" : t == NpyType::float64 ? "float64" : "int64";
}

NpyArray openArray (const std::string& path)
{
    std::error_code ec;
    if (! fs::exists (path, ec))
        throw Error (path, "missing file");
    if (! fs::is_regular_file (path, ec))
        throw Error (path, "not a regular file");
    auto array = readNpy (path, true);
    if (array.type() == NpyType::int64)
        throw Error (path, "unsupported element type", "float32 or float64", typeName (array.type()));
    return array;
}

int64_t checkMelShape (const NpyArray& mel, const std::string& path)
{
    const auto& s = mel.shape();
    if (s.size() != 2 || s[1] != layout::melBins)
        throw Error (path, "wrong mel shape", "(90 x seconds, 128)", mel.shapeText());
    if (s[0] <= 0 || s[0] % layout::melFps != 0)
        throw Error (path, "mel length is not a positive whole number of seconds at 90 Hz", "a multiple of 90 frames",
                     std::to_string (s[0]));
    return s[0];
}

int64_t checkMotionShape (const NpyArray& motion, const std::string& path)
{
    const auto& s = motion.shape();
    if (s.size() != 3 || s[1] != layout::joints || s[2] != layout::coords)
        throw Error (path, "wrong motion shape", "(30 x seconds, 13, 2)", motion.shapeText());
    if (s[0] <= 0 || s[0] % layout::motionFps != 0)
        throw Error (path, "motion length is not a positive whole number of seconds at 30 fps",
                     "a multiple of 30 frames", std::to_string (s[0]));
    return s[0];
}

/** Asks the kernel to read a mapped range ahead (page-aligned; harmless when it is cached already). */
void prefetch (const void* start, std::size_t bytes)
{
    static const auto page = std::size_t (::sysconf (_SC_PAGESIZE));
    const auto begin = reinterpret_cast<std::uintptr_t> (start) & ~(page - 1);
    const auto end = reinterpret_cast<std::uintptr_t> (start) + bytes;
    ::madvise (reinterpret_cast<void*> (begin), end - begin, MADV_WILLNEED);
}

void copyRows (const NpyArray& array, int64_t firstValue, int64_t count, float* out)
{
    if (array.type() == NpyType::float32)
    {
        const auto* src = static_cast<const float*> (array.data()) + firstValue;
        prefetch (src, std::size_t (count) * sizeof (float));
        std::memcpy (out, src, std::size_t (count) * sizeof (float));
        return;
    }
    const auto* src = static_cast<const double*> (array.data()) + firstValue;
    prefetch (src, std::size_t (count) * sizeof (double));
    for (int64_t i = 0; i < count; ++i)
        out[i] = float (src[i]);
}

/** The data offset and size of an .npy file that readNpy has accepted (the header length is in bytes 8..11). */
ClipInfo::FileLayout layoutOf (const std::string& path, const NpyArray& array)
{
    ClipInfo::FileLayout f;
    std::ifstream in (path, std::ios::binary);
    unsigned char prefix[12] {};
    in.read (reinterpret_cast<char*> (prefix), 12);
    const bool v1 = prefix[6] == 1;
    const std::size_t headerLen =
        v1 ? std::size_t (prefix[8] | (prefix[9] << 8))
           : std::size_t (prefix[8] | (prefix[9] << 8) | (prefix[10] << 16)) | (std::size_t (prefix[11]) << 24);
    f.dataOffset = (v1 ? 10 : 12) + headerLen;
    f.fileBytes = std::size_t (fs::file_size (path));
    f.float64 = array.type() == NpyType::float64;
    return f;
}

/** Reads count values from value index first of an .npy file with one positioned read, checking the file is
    unchanged. */
void preadValues (const std::string& path, const ClipInfo::FileLayout& f, int64_t first, int64_t count, float* out)
{
    const int fd = ::open (path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        throw Error (path, std::string ("cannot open file: ") + std::strerror (errno));
    struct stat st
    {
    };
    ::fstat (fd, &st);
    if (std::size_t (st.st_size) != f.fileBytes)
    {
        ::close (fd);
        throw Error (path, "file changed since the dataset was opened", std::to_string (f.fileBytes) + " bytes",
                     std::to_string (st.st_size) + " bytes");
    }
    const std::size_t element = f.float64 ? 8 : 4, bytes = std::size_t (count) * element;
    std::vector<double> wide (f.float64 ? std::size_t (count) : 0);
    auto* dest = f.float64 ? static_cast<void*> (wide.data()) : static_cast<void*> (out);
    std::size_t done = 0;
    while (done < bytes)
    {
        const auto got = ::pread (fd, static_cast<char*> (dest) + done, bytes - done,
                                  off_t (f.dataOffset + std::size_t (first) * element + done));
        if (got <= 0 && ! (got < 0 && errno == EINTR))
        {
            ::close (fd);
            throw Error (path, got == 0 ? "file ended early (truncated since opening)"
                                        : std::string ("read failed: ") + std::strerror (errno));
        }
        done += std::size_t (std::max<ssize_t> (got, 0));
    }
    ::close (fd);
    for (std::size_t i = 0; i < wide.size(); ++i)
        out[i] = float (wide[i]);
}

NpyArray openChecked (const std::string& path, const std::vector<int64_t>& shape)
{
    auto array = readNpy (path, true);
    if (array.shape() != shape || array.type() == NpyType::int64)
        throw Error (path, "file changed since the dataset was opened", shapeToString (shape), array.shapeText());
    return array;
}
} // namespace

ConductorDataset::ConductorDataset (const std::string& root, const std::string& split, BadFolderPolicy policy)
{
    std::error_code ec;
    if (! fs::is_directory (root, ec))
        throw Error (root, "dataset root is not a folder (expected <root>/{train,val,test}/<k>/{mel.npy, motion.npy})");
    splitFolder = (fs::path (root) / split).string();
    scan (policy);
}

ConductorDataset ConductorDataset::openFolder (const std::string& folder, BadFolderPolicy policy)
{
    ConductorDataset d;
    d.splitFolder = folder;
    d.scan (policy);
    return d;
}

void ConductorDataset::scan (BadFolderPolicy policy)
{
    std::error_code ec;
    if (! fs::is_directory (splitFolder, ec))
        throw Error (splitFolder, "split folder is missing (expected <root>/<split>/<k>/{mel.npy, motion.npy})");
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator (splitFolder))
        if (entry.is_directory() && entry.path().filename().string().front() != '.')
            names.push_back (entry.path().filename().string());
    std::sort (names.begin(), names.end(), folderOrder);
    for (const auto& name : names)
    {
        try
        {
            clips.push_back (inspectFolder ((fs::path (splitFolder) / name).string()));
        }
        catch (const Error& e)
        {
            if (policy == BadFolderPolicy::fail)
                throw;
            skipped.push_back (e.what());
        }
    }
    if (clips.empty())
        throw Error (splitFolder, "no valid clip folder <k>/{mel.npy, motion.npy} among "
                                      + std::to_string (names.size()) + " folders"
                                      + (skipped.empty() ? std::string() : "; first problem: " + skipped.front()));
}

ClipInfo ConductorDataset::inspectFolder (const std::string& folder)
{
    ClipInfo c;
    c.folder = folder;
    c.name = fs::path (folder).filename().string();
    c.melPath = (fs::path (folder) / "mel.npy").string();
    c.motionPath = (fs::path (folder) / "motion.npy").string();
    const auto mel = openArray (c.melPath);
    const auto melFrames = checkMelShape (mel, c.melPath);
    const auto motion = openArray (c.motionPath);
    const auto motionFrames = checkMotionShape (motion, c.motionPath);
    c.melFile = layoutOf (c.melPath, mel);
    c.motionFile = layoutOf (c.motionPath, motion);
    if (melFrames != motionFrames * layout::melPerMotion) // neither file is wrong alone: the clip is
        throw Error (c.folder, "mel.npy and motion.npy disagree in length: " + std::to_string (melFrames)
                                   + " mel frames (" + formatNumber (double (melFrames) / layout::melFps, 2)
                                   + " s at 90 Hz) against " + std::to_string (motionFrames) + " motion frames ("
                                   + formatNumber (double (motionFrames) / layout::motionFps, 2) + " s at 30 fps)");
    c.motionFrames = int (motionFrames);
    return c;
}

const ClipInfo& ConductorDataset::clip (int index) const
{
    check (index >= 0 && index < size(), "clip index " + std::to_string (index) + " out of range for " + splitFolder);
    return clips[std::size_t (index)];
}

int64_t ConductorDataset::totalSeconds() const
{
    int64_t s = 0;
    for (const auto& c : clips)
        s += c.seconds();
    return s;
}

uint64_t ConductorDataset::fingerprint() const
{
    uint64_t h = 1469598103934665603ull;
    auto mix = [&h] (const std::string& s)
    {
        for (unsigned char ch : s)
            h = (h ^ ch) * 1099511628211ull;
        h = (h ^ 0xff) * 1099511628211ull;
    };
    for (const auto& c : clips)
        mix (c.name + ":" + std::to_string (c.motionFrames));
    return h;
}

void ConductorDataset::readWindow (int clipIndex, int startFrame, int frames, float* mel, float* motion) const
{
    const auto& c = clip (clipIndex);
    if (startFrame < 0 || frames <= 0 || startFrame + frames > c.motionFrames)
        throw Error (c.folder, "window outside the clip", "frames within [0, " + std::to_string (c.motionFrames) + ")",
                     "[" + std::to_string (startFrame) + ", " + std::to_string (startFrame + frames) + ")");
    const int64_t m = layout::melPerMotion;
    if (reads == WindowReads::positioned)
    {
        if (mel != nullptr)
            preadValues (c.melPath, c.melFile, m * startFrame * layout::melBins, m * frames * layout::melBins, mel);
        preadValues (c.motionPath, c.motionFile, int64_t (startFrame) * motionValues, int64_t (frames) * motionValues,
                     motion);
        return;
    }
    if (mel != nullptr)
        copyRows (openChecked (c.melPath, { c.melFrames(), layout::melBins }), m * startFrame * layout::melBins,
                  m * frames * layout::melBins, mel);
    const auto motionArray = openChecked (c.motionPath, { c.motionFrames, layout::joints, layout::coords });
    copyRows (motionArray, int64_t (startFrame) * motionValues, int64_t (frames) * motionValues, motion);
}

MelFrames ConductorDataset::readMel (int clipIndex) const
{
    const auto& c = clip (clipIndex);
    MelFrames m { c.melFrames(), std::vector<float> (std::size_t (c.melFrames()) * layout::melBins) };
    copyRows (openChecked (c.melPath, { c.melFrames(), layout::melBins }), 0, int64_t (m.values.size()),
              m.values.data());
    return m;
}

Motion ConductorDataset::readMotion (int clipIndex) const
{
    const auto& c = clip (clipIndex);
    Motion m { c.motionFrames, std::vector<float> (std::size_t (c.motionFrames) * motionValues) };
    copyRows (openChecked (c.motionPath, { c.motionFrames, layout::joints, layout::coords }), 0, int64_t (m.xy.size()),
              m.xy.data());
    return m;
}

namespace
{
/** The numbers of truth[key] (an array); empty when absent. */
std::vector<double> numbersOf (const nlohmann::json& truth, const char* key)
{
    std::vector<double> out;
    if (truth.contains (key) && truth[key].is_array())
        for (const auto& v : truth[key])
            if (v.is_number())
                out.push_back (v.get<double>());
    return out;
}

/** truth.json of a folder, or a discarded value. */
nlohmann::json readTruth (const std::string& folder)
{
    std::ifstream in (folder + "/truth.json");
    return in ? nlohmann::json::parse (in, nullptr, false) : nlohmann::json (nlohmann::json::value_t::discarded);
}

/** The conducted beats per bar at time t from truth.json's meter list (4 when it says nothing). */
int beatsPerBarAt (const nlohmann::json& truth, double t)
{
    int beats = 4;
    if (truth.contains ("meter") && truth["meter"].is_array())
        for (const auto& m : truth["meter"])
            if (m.value ("start", 0.0) <= t + 1e-6)
                beats = std::max (1, m.value ("conductedBeatsPerBar", beats));
    return beats;
}
} // namespace

std::vector<double> readTruthBeats (const std::string& folder)
{
    const auto truth = readTruth (folder);
    return truth.is_discarded() ? std::vector<double> {} : numbersOf (truth, "beats");
}

BeatGrid readTruthGrid (const std::string& folder)
{
    const auto truth = readTruth (folder);
    BeatGrid grid;
    if (truth.is_discarded())
        return grid;
    grid.seconds = numbersOf (truth, "beats");
    const auto downbeats = numbersOf (truth, "downbeats");
    std::size_t next = 0;
    int sinceDownbeat = -1; // before the first downbeat: counted back from it
    for (double b : grid.seconds)
    {
        while (next < downbeats.size() && downbeats[next] < b - 1e-6)
            ++next;
        const bool down = next < downbeats.size() && std::abs (downbeats[next] - b) < 1e-6;
        sinceDownbeat = down ? 0 : sinceDownbeat < 0 ? -1 : sinceDownbeat + 1;
        grid.beatsPerBar.push_back (beatsPerBarAt (truth, b));
        grid.indexInBar.push_back (sinceDownbeat);
    }
    for (std::size_t i = grid.seconds.size(); i-- > 0;) // the pick-up beats count back from the first downbeat
        if (grid.indexInBar[i] < 0)
            grid.indexInBar[i] = i + 1 < grid.seconds.size()
                                     ? (grid.indexInBar[i + 1] + grid.beatsPerBar[i] - 1) % grid.beatsPerBar[i]
                                     : 0;
    for (std::size_t i = 0; i < grid.seconds.size(); ++i)
        grid.indexInBar[i] %= grid.beatsPerBar[i];
    return grid;
}

} // namespace ictus
