// Issue 28's decoder work: the beat network's activations of many recordings computed once, then decoded again with
// other decoder settings (milliseconds a piece), so that docs/beats/consistency.py measures a decoder change on every
// recording and alteration in seconds instead of half an hour.
// Usage: beat_sweep activations MODEL ROOT               ROOT/*/{*.wav,*.ogg,*.mp3} -> ROOT/*/act/NAME.npy (frames x 2)
//        beat_sweep decode ROOT SUBDIR [KEY=VALUE ...]    ROOT/*/act/NAME.npy -> ROOT/*/SUBDIR/NAME.beats.txt
// KEY is a BeatDecoderOptions field: tempoChange, beatShare, minBpm, maxBpm, normalized (0/1), preferredBpm,
// preferredOctaves. Not part of Ictus: a reading aid for the decoder's defaults.
#include "audio/MelSpectrogram.h"
#include "ictus/Error.h"
#include "core/Npy.h"
#include "core/Threads.h"
#include "data/BeatFile.h"
#include "diffusion/DiffusionCheckpoint.h"
#include "beats/BeatDecoder.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

namespace fs = std::filesystem;
using namespace ictus;

namespace
{
bool isAudio (const fs::path& p)
{
    const auto e = p.extension().string();
    return e == ".wav" || e == ".ogg" || e == ".mp3";
}

void writeActivations (const std::string& modelPath, const fs::path& root)
{
    auto model = loadDiffusionModel (modelPath);
    check (bool (model->beat_net), modelPath + ": no beat network");
    for (const auto& track : fs::directory_iterator (root))
    {
        if (! track.is_directory())
            continue;
        fs::create_directories (track.path() / "act");
        for (const auto& file : fs::directory_iterator (track.path()))
        {
            const auto out = track.path() / "act" / (file.path().stem().string() + ".npy");
            if (! isAudio (file.path()) || fs::exists (out))
                continue;
            const auto mel = melSpectrogram (loadExcerptForMel (file.path().string(), 0.0, 0.0));
            const auto a = model->beat_net->activations (mel.values.data(), mel.frames);
            std::vector<float> both;
            for (std::size_t i = 0; i < a.beat.size(); ++i)
                both.push_back (a.beat[i]), both.push_back (a.downbeat[i]);
            writeNpy (out.string(), both.data(), { int64_t (a.beat.size()), 2 });
        }
        std::fprintf (stderr, "%s\n", track.path().filename().c_str());
    }
}

BeatDecoderOptions decoderOptions (int argc, char** argv, int first)
{
    BeatDecoderOptions o;
    std::map<std::string, double*> fields { { "tempoChange", &o.tempoChange },
                                            { "beatShare", &o.beatShare },
                                            { "minBpm", &o.minBpm },
                                            { "maxBpm", &o.maxBpm },
                                            { "preferredBpm", &o.preferredBpm },
                                            { "preferredOctaves", &o.preferredOctaves } };
    for (int i = first; i < argc; ++i)
    {
        const std::string arg = argv[i];
        const auto eq = arg.find ('=');
        check (eq != std::string::npos, "expected KEY=VALUE, got " + arg);
        const auto key = arg.substr (0, eq);
        const double value = std::atof (arg.c_str() + eq + 1);
        if (key == "normalized")
            o.normalizedTempoChange = value != 0;
        else
        {
            check (fields.count (key) == 1, "unknown decoder setting " + key);
            *fields[key] = value;
        }
    }
    return o;
}

void decode (const fs::path& root, const std::string& subdir, const BeatDecoderOptions& options)
{
    for (const auto& track : fs::directory_iterator (root))
    {
        if (! fs::is_directory (track.path() / "act"))
            continue;
        fs::create_directories (track.path() / subdir);
        for (const auto& file : fs::directory_iterator (track.path() / "act"))
        {
            const auto values = readNpy (file.path().string()).toFloats();
            std::vector<float> beat, downbeat;
            for (std::size_t i = 0; i + 1 < values.size(); i += 2)
                beat.push_back (values[i]), downbeat.push_back (values[i + 1]);
            const auto grid = decodeBars (decodeBeats (beat, options), downbeat);
            std::ofstream (track.path() / subdir / (file.path().stem().string() + ".beats.txt"))
                << formatBeatList (grid);
        }
    }
}
} // namespace

int main (int argc, char** argv)
{
    try
    {
        const std::string mode = argc > 1 ? argv[1] : "";
        if (mode == "activations" && argc == 4)
        {
            setThreadCount (1); // beside other work: one core
            writeActivations (argv[2], argv[3]);
        }
        else if (mode == "decode" && argc >= 4)
            decode (argv[2], argv[3], decoderOptions (argc, argv, 4));
        else
        {
            std::fprintf (stderr,
                          "usage: beat_sweep activations MODEL ROOT | beat_sweep decode ROOT SUBDIR [KEY=VALUE ...]\n");
            return 2;
        }
        return 0;
    }
    catch (const std::exception& e)
    {
        std::fprintf (stderr, "error: %s\n", e.what());
        return 1;
    }
}
