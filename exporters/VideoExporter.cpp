#include "VideoExporter.h"

#include "MusicFeed.h"
#include "VideoEncoder.h"
#include "core/AtomicFile.h"
#include "ictus/Error.h"
#include "data/Smoothing.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <thread>

namespace ictus
{

namespace
{
void checkOptions (const std::string& path, const VideoOptions& options)
{
    const bool sizeOk = options.width >= 16 && options.height >= 16 && options.width <= 8192 && options.height <= 8192
                        && options.width % 2 == 0 && options.height % 2 == 0;
    if (! sizeOk)
        throw Error (path, "bad video size", "even width and height from 16 to 8192",
                     std::to_string (options.width) + "x" + std::to_string (options.height));
    if (options.crf < 0 || options.crf > 51)
        throw Error (path, "bad H.264 quality (crf)", "0 to 51", std::to_string (options.crf));
}

/** The overlay of one frame: beat flash, elapsed time, title. */
PainterOverlay overlayAt (const VideoOptions& options, const std::vector<double>& beats, int frame)
{
    PainterOverlay overlay;
    const double seconds = frame / double (layout::motionFps);
    overlay.beatFlash = beatFlashAt (beats, seconds, options.beatFlashSeconds);
    overlay.title = options.title;
    if (options.showElapsed)
        overlay.elapsed = formatElapsed (seconds);
    return overlay;
}

/** Paints frames ahead of the encoder on its own thread, into a small ring of images (memory stays constant). */
class FramePainter
{
public:
    FramePainter (const Motion& m, const VideoOptions& o) : motion (m), options (o), painter (o.style)
    {
        beats = options.beatTimes;
        std::sort (beats.begin(), beats.end());
        for (auto& image : ring)
            image = PixelImage (options.width, options.height);
        worker = std::thread ([this] { run(); });
    }

    ~FramePainter()
    {
        {
            std::lock_guard<std::mutex> lock (mutex);
            stopping = true;
        }
        changed.notify_all();
        worker.join();
    }

    /** Waits for frame f (frames are taken in order) and returns its image, valid until release(). */
    const PixelImage& take (int f)
    {
        std::unique_lock<std::mutex> lock (mutex);
        changed.wait (lock, [&] { return painted > f; });
        return ring[std::size_t (f) % ring.size()];
    }

    /** Gives frame f's image back for painting a later frame. */
    void release (int f)
    {
        {
            std::lock_guard<std::mutex> lock (mutex);
            consumed = f + 1;
        }
        changed.notify_all();
    }

private:
    void run()
    {
        for (int f = 0; f < motion.frames; ++f)
        {
            {
                std::unique_lock<std::mutex> lock (mutex);
                changed.wait (lock, [&] { return stopping || f - consumed < int (ring.size()); });
                if (stopping)
                    return;
            }
            painter.paint (ring[std::size_t (f) % ring.size()], motion, f, overlayAt (options, beats, f));
            {
                std::lock_guard<std::mutex> lock (mutex);
                painted = f + 1;
            }
            changed.notify_all();
        }
    }

    const Motion& motion;
    const VideoOptions& options;
    const ConductorPainter painter;
    std::vector<double> beats;
    std::array<PixelImage, 3> ring;
    std::mutex mutex;
    std::condition_variable changed;
    int painted = 0, consumed = 0;
    bool stopping = false;
    std::thread worker;
};

/** Draws and encodes every frame, feeding the audio that belongs to each frame's time span. */
void encodeAll (const std::string& temp, const std::string& path, const Motion& motion, MusicFeed& music,
                const VideoOptions& options, const ExportControl& control)
{
    video::EncoderSettings settings;
    settings.width = options.width;
    settings.height = options.height;
    settings.fps = layout::motionFps;
    settings.totalFrames = motion.frames;
    settings.crf = options.crf;
    settings.preset = options.preset;
    settings.audioChannels = music.channels();
    settings.audioInputRate = music.sampleRate();
    settings.audioBitrate = options.audioBitrate;
    video::Mp4Encoder encoder (temp, path, settings);
    FramePainter frames (motion, options);
    for (int f = 0; f < motion.frames; ++f)
    {
        if (f % 8 == 0)
            control.update (double (f) / motion.frames, path);
        const PixelImage& image = frames.take (f);
        encoder.addVideoFrame (image.data.data(), image.stride);
        frames.release (f);
        if (music.present())
            music.feedUpTo (std::size_t (std::llround ((f + 1.0) * music.sampleRate() / layout::motionFps)), encoder);
    }
    control.throwIfCancelled (path);
    encoder.finish();
    control.update (1.0, path);
}
} // namespace

double beatFlashAt (const std::vector<double>& sortedBeats, double seconds, double fade)
{
    if (sortedBeats.empty() || fade <= 0)
        return 0.0;
    auto after = std::upper_bound (sortedBeats.begin(), sortedBeats.end(), seconds + 1e-9);
    if (after == sortedBeats.begin())
        return 0.0;
    const double since = seconds - *(after - 1);
    return since < fade ? 1.0 - std::max (since, 0.0) / fade : 0.0;
}

namespace
{
void exportWithFeed (const std::string& path, const Motion& motion, MusicFeed& music, const VideoOptions& options,
                     const ExportControl& control)
{
    const Motion smoothed = options.smooth ? smoothing::smoothMotion (motion) : Motion {};
    const Motion& drawn = options.smooth ? smoothed : motion;
    writeFileAtomically (path,
                         [&] (const std::string& temp) { encodeAll (temp, path, drawn, music, options, control); });
}
} // namespace

void exportVideo (const std::string& path, const Motion& motion, const VideoAudio& audio, const VideoOptions& options,
                  const ExportControl& control)
{
    checkExportableMotion (motion, path);
    checkOptions (path, options);
    MusicFeed music (audio, path);
    exportWithFeed (path, motion, music, options, control);
}

void exportVideoWithAudioFile (const std::string& path, const Motion& motion, const std::string& audioPath,
                               const VideoOptions& options, const ExportControl& control, double audioStartSeconds)
{
    checkExportableMotion (motion, path);
    checkOptions (path, options);
    MusicFeed music (audioPath, audioStartSeconds, path);
    exportWithFeed (path, motion, music, options, control);
}

} // namespace ictus
