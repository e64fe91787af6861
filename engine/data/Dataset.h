#pragma once

#include "ictus/Types.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace ictus
{

/** What to do with a folder whose mel.npy / motion.npy is missing or malformed. */
enum class BadFolderPolicy
{
    skip, ///< leave it out and keep its one-line reason in ConductorDataset::problems()
    fail  ///< throw the ictus::Error naming the file
};

/** One valid folder of the dataset: its files and its length (checked from the .npy headers, never loaded). */
struct ClipInfo
{
    std::string folder;     ///< <root>/<split>/<k>
    std::string name;       ///< <k>
    std::string melPath;    ///< <folder>/mel.npy, (90 s, 128)
    std::string motionPath; ///< <folder>/motion.npy, (30 s, 13, 2)
    int motionFrames = 0;   ///< 30 s (whole seconds)

    /** Where the data lies in each file (from its header), so windows are read with one pread. */
    struct FileLayout
    {
        std::size_t dataOffset = 0; ///< bytes before the first element
        std::size_t fileBytes = 0;  ///< the file size when opened (a change means the file was replaced)
        bool float64 = false;       ///< stored as float64 (converted to float32 on reading)
    };
    FileLayout melFile, motionFile;

    /** The length in whole seconds. */
    int seconds() const { return motionFrames / layout::motionFps; }

    /** The number of mel frames (3 per motion frame). */
    int melFrames() const { return motionFrames * layout::melPerMotion; }
};

/** How windows are read from the files. */
enum class WindowReads
{
    positioned, ///< one pread per window into the destination (default: measured faster, no page-table churn)
    memoryMap   ///< core/Npy.h readNpy memory maps, copied from
};

/**
 * One split of ConductorMotion100 (spec §1): <root>/<split>/<k>/{mel.npy, motion.npy}. Opening checks every
 * folder from the .npy headers only (memory-mapped, so the ~15 GB train split is never read at open and never held
 * in memory); windows are read on demand, only their own bytes. Thread-safe for concurrent reads.
 */
class ConductorDataset
{
public:
    /** Opens <root>/<split> (split: train, val or test, or any sub-folder name). Throws when the split folder is
     * missing or holds no valid clip. */
    ConductorDataset (const std::string& root, const std::string& split,
                      BadFolderPolicy policy = BadFolderPolicy::skip);

    /** Opens one folder of clips directly: <splitFolder>/<k>/{mel.npy, motion.npy}. */
    static ConductorDataset openFolder (const std::string& splitFolder, BadFolderPolicy policy = BadFolderPolicy::skip);

    /** The number of valid clips. */
    int size() const { return int (clips.size()); }

    /** The valid clips, ordered by folder name (numerically when the names are numbers, as 0..5268). */
    const std::vector<ClipInfo>& clipList() const { return clips; }

    /** One clip (index checked). */
    const ClipInfo& clip (int index) const;

    /** One line per skipped folder: "<file>: <problem> (expected X, got Y)". */
    const std::vector<std::string>& problems() const { return skipped; }

    /** The split folder this dataset reads. */
    const std::string& folder() const { return splitFolder; }

    /** The total length of the valid clips in seconds. */
    int64_t totalSeconds() const;

    /** A hash of the clip names and lengths, to check that a resumed run reads the same data. */
    uint64_t fingerprint() const;

    /**
     * Copies an aligned window of a clip: motion frames [start, start + frames) into motion (frames x 13 x 2 floats)
     * and mel frames [3 start, 3 (start + frames)) into mel (3 frames x 128 floats). Throws ictus::Error naming the
     * file when the window leaves the clip or the file changed since opening. mel may be null: motion only.
     */
    void readWindow (int clipIndex, int startFrame, int frames, float* mel, float* motion) const;

    /** Chooses how windows are read (before sharing the dataset between threads). */
    void setWindowReads (WindowReads mode) { reads = mode; }

    /** A whole clip's mel. */
    MelFrames readMel (int clipIndex) const;

    /** A whole clip's motion. */
    Motion readMotion (int clipIndex) const;

    /** Checks one folder from its headers: returns its ClipInfo or throws the one-line ictus::Error naming the bad
     * file. */
    static ClipInfo inspectFolder (const std::string& folder);

private:
    ConductorDataset() = default;
    void scan (BadFolderPolicy policy);

    std::string splitFolder;
    std::vector<ClipInfo> clips;
    std::vector<std::string> skipped;
    WindowReads reads = WindowReads::positioned;
};

/** The true beats in seconds of a synthetic clip folder (its truth.json, from `ictus synth-data`); empty when the
    folder has none or it cannot be read. */
std::vector<double> readTruthBeats (const std::string& folder);

/** The true beats and bars of a synthetic clip folder (truth.json's beats, downbeats and conducted beats per bar
    of its meters); no beats when the folder has none. */
BeatGrid readTruthGrid (const std::string& folder);

} // namespace ictus
