#include "ExportJob.h"

#if ICTUS_HAVE_EXPORTERS
 #include "GltfExporter.h"
 #include "VideoExporter.h"
#endif

namespace ictus
{

bool ExportJob::available()
{
    return ICTUS_HAVE_EXPORTERS != 0;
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

void ExportJob::run()
{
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
