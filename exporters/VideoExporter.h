#pragma once

#include "ConductorPainter.h"
#include "ExportControl.h"
#include "ictus/Types.h"

#include <cstddef>
#include <string>
#include <vector>

namespace ictus
{

/** The music to put under the video: interleaved float samples (L R L R ...), nominally in [-1, 1]. */
struct VideoAudio
{
    const float* samples = nullptr; ///< frames * channels values; nullptr or 0 frames: no audio stream
    std::size_t frames = 0;         ///< sample frames (samples per channel)
    int channels = 0;               ///< 1 or more (more than 2 are mixed down to stereo)
    int sampleRate = 0;             ///< samples per second per channel
};

/** Options of the MP4 export. */
struct VideoOptions
{
    int width = 1280;                 ///< even, at least 16
    int height = 720;                 ///< even, at least 16
    PainterStyle style;               ///< the painter's style (palette, trails, markers)
    std::vector<double> beatTimes;    ///< music beats in seconds: each flashes a frame around the picture (empty: none)
    double beatFlashSeconds = 0.15;   ///< how long a flash fades
    bool showElapsed = false;         ///< elapsed time at the bottom left
    std::string title;                ///< a title at the top left (empty: none)
    bool smooth = false;              ///< Savitzky-Golay smoothing (window 19, order 5, as §8) before drawing
    int crf = 20;                     ///< libx264 constant rate factor (0 = lossless .. 51)
    std::string preset = "superfast"; ///< libx264 preset (superfast: ~2x the bytes of veryfast, ~0.7x the CPU)
    int audioBitrate = 192000;        ///< AAC bits per second
};

/**
 * Writes an MP4: H.264 (libx264, yuv420p, 30 fps, one frame per motion frame, drawn by ConductorPainter) and, when
 * audio is given, AAC of that audio, both starting at t = 0 and of equal duration (the audio is cut or padded with
 * silence to the motion's length), with +faststart. Frames are encoded as they are drawn: memory stays constant
 * whatever the length. Bad input (no frames, non-finite coordinates, bad size or audio, unwritable path) throws
 * ictus::Error and leaves no file behind; the export reports progress and can be cancelled through `control`.
 */
void exportVideo (const std::string& path, const Motion& motion, const VideoAudio& audio = {},
                  const VideoOptions& options = {}, const ExportControl& control = {});

/** Like exportVideo, with the music of an audio file from `audioStartSeconds` on, read block by block while the
    video is encoded (memory stays constant whatever the length); a file that does not open, or has no audio after
    the start, throws ictus::Error naming it before anything is written. */
void exportVideoWithAudioFile (const std::string& path, const Motion& motion, const std::string& audioPath,
                               const VideoOptions& options = {}, const ExportControl& control = {},
                               double audioStartSeconds = 0.0);

/** The beat-flash strength at a time: 1 at a beat, fading linearly to 0 over `fade` seconds (beats sorted). */
double beatFlashAt (const std::vector<double>& sortedBeats, double seconds, double fade);

} // namespace ictus
