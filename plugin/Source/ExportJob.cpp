#include "ExportJob.h"

#if ICTUS_HAVE_EXPORTERS
 #include "BeatExporter.h"
 #include "GltfExporter.h"
 #include "VideoExporter.h"
#endif

#include <cstring>

namespace ictus
{

bool ExportJob::available()
{
    return ICTUS_HAVE_EXPORTERS != 0;
}

/** The path of a beat export's files less their endings. */
[[maybe_unused]] static juce::String beatStem (const juce::File& target)
{
    auto path = target.getFullPathName();
    for (const char* ending : { ".beats.txt", ".labels.txt", ".tempo.mid", ".txt", ".mid" })
        if (path.endsWithIgnoreCase (ending))
            return path.dropLastCharacters (int (std::strlen (ending)));
    return path;
}

juce::String ExportJob::exportBeats (const juce::File& target, const BeatGrid& beats)
{
#if ICTUS_HAVE_EXPORTERS
    try
    {
        const auto stem = beatStem (target);
        ictus::exportBeats (stem.toStdString(), beats,
                            "# beats the model followed: seconds from the host timeline's start, "
                            "place in the bar (1 = downbeat)\n");
        return "Exported beats to " + stem + ".beats.txt, .labels.txt and .tempo.mid";
    }
    catch (const std::exception& e)
    {
        return "Beat export failed: " + juce::String (e.what());
    }
    catch (...)
    {
        return "Beat export failed: unknown error";
    }
#else
    return "Export is not available: this build has no exporters";
#endif
}

bool ExportJob::start (Request request)
{
    if (isThreadRunning())
        return false;
    job = std::move (request);
    cancelled = false;
    fraction = 0.0;
    setMessage ("Exporting " + job.target.getFileName());
    startThread (juce::Thread::Priority::low);
    return true;
}

void ExportJob::cancelAndWait()
{
    cancelled = true;
    stopThread (30000);
}

juce::String ExportJob::message() const
{
    std::lock_guard<std::mutex> guard (lock);
    return lastMessage;
}

void ExportJob::setMessage (const juce::String& m)
{
    std::lock_guard<std::mutex> guard (lock);
    lastMessage = m;
}

bool ExportJob::waitAsAsked()
{
    if (job.waitWhile)
    {
        setMessage ("Export waits for " + job.waitingFor);
        while (! cancelled && ! threadShouldExit() && job.waitWhile())
            wait (20);
        if (cancelled || threadShouldExit())
            return false;
        setMessage ("Exporting " + job.target.getFileName());
    }
    if (job.fill)
        job.fill (job);
    return true;
}

void ExportJob::run()
{
    try
    {
        if (! waitAsAsked())
        {
            setMessage ("Export cancelled");
            fraction = 1.0;
            return;
        }
    }
    catch (const std::exception& e) // taking the motion and audio (out of memory): never past this thread
    {
        setMessage ("Export failed: " + juce::String (e.what()));
        fraction = 1.0;
        return;
    }
    catch (...)
    {
        setMessage ("Export failed: unknown error");
        fraction = 1.0;
        return;
    }
#if ICTUS_HAVE_EXPORTERS
    ExportControl control;
    control.progress = [this] (double f) { fraction = f; };
    control.cancel = &cancelled;
    const auto path = job.target.getFullPathName().toStdString();
    try
    {
        if (job.kind == Kind::gltf)
        {
            GltfOptions options;
            options.modelId = job.modelId;
            options.sourceAudio = "captured host audio";
            options.beatSeconds = job.beatTimes;
            exportGltf (path, job.motion, options, control);
        }
        else
        {
            VideoOptions options;
            options.beatTimes = job.beatTimes;
            options.showElapsed = true;
            VideoAudio audio { job.audio.data(), job.audio.size(), 1, 22050 };
            exportVideo (path, job.motion, audio, options, control);
        }
        setMessage ("Exported " + job.target.getFullPathName());
    }
    catch (const std::exception& e)
    {
        setMessage (cancelled ? juce::String ("Export cancelled") : "Export failed: " + juce::String (e.what()));
    }
    catch (...)
    {
        setMessage ("Export failed: unknown error");
    }
#else
    setMessage ("Export is not available: this build has no exporters");
#endif
    fraction = 1.0;
}

} // namespace ictus
