// Writes the exporters' outputs for a motion, so anyone can try them in other tools (scripts/npm/check-viewers.sh):
//   exporters_demo <out-folder> [motion .npy (frames, 13, 2), .json or .csv] [audio file]
// Without a motion file it uses a synthetic conductor (10 s). Writes conductor.glb, conductor.gltf (+ .bin),
// conductor.mp4, conductor.csv, conductor.json, conductor.npy and frame.png.
#include "ConductorPainter.h"
#include "GltfExporter.h"
#include "MotionReader.h"
#include "RawExporter.h"
#include "TestMotion.h"
#include "VideoExporter.h"
#include "ictus/Error.h"

#include <cstdio>

using namespace ictus;

int main (int argc, char** argv)
{
    if (argc < 2)
    {
        std::fprintf (stderr, "usage: exporters_demo <out-folder> [motion.npy] [audio file]\n");
        return 2;
    }
    try
    {
        const std::string out = argv[1];
        const Motion motion =
            argc > 2 && std::string (argv[2]) != "-" ? readMotionFile (argv[2]) : test::conductingMotion (300);
        GltfOptions gltf;
        gltf.modelId = "demo";
        gltf.sourceAudio = argc > 3 ? argv[3] : "";
        exportGltf (out + "/conductor.glb", motion, gltf);
        exportGltf (out + "/conductor.gltf", motion, gltf);
        exportCsv (out + "/conductor.csv", motion);
        exportJson (out + "/conductor.json", motion);
        exportNpy (out + "/conductor.npy", motion);
        VideoOptions video;
        video.showElapsed = true;
        video.title = "Ictus";
        if (argc > 3)
            exportVideoWithAudioFile (out + "/conductor.mp4", motion, argv[3], video);
        else
            exportVideo (out + "/conductor.mp4", motion, {}, video);
        PixelImage image (1280, 720);
        ConductorPainter().paint (image, motion, std::min (motion.frames - 1, 60));
        writePng (image, out + "/frame.png");
        std::printf ("wrote %d frames (%.1f s) to %s\n", motion.frames, motion.seconds(), out.c_str());
        return 0;
    }
    catch (const std::exception& e)
    {
        std::fprintf (stderr, "error: %s\n", e.what());
        return 1;
    }
}
