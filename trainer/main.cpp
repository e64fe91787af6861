// ictus: train, evaluate, generate, import, make synthetic data. Every subcommand is a thin layer over the engine.
#include "commands/Commands.h"
#include "core/Error.h"

#include <cstdio>
#include <exception>

extern "C"
{
#include <libavutil/log.h>
}

int main (int argc, char** argv)
{
    std::setvbuf (stdout, nullptr, _IOLBF, 0); // progress lines appear at once in logs, too
    av_log_set_level (AV_LOG_ERROR);            // FFmpeg's warnings ("could not update timestamps ...") are not ours to print
    CLI::App app { "Ictus: music in, orchestral conductor motion out (Diffusion-Conductor)", "ictus" };
    app.require_subcommand (1);
    ictus::cli::addGenerateCommand (app);
    ictus::cli::addBeatsCommand (app);
    ictus::cli::addImportCommand (app);
    ictus::cli::addInfoCommand (app);
    ictus::cli::addStripCommand (app);
    ictus::cli::addSynthDataCommand (app);
    ictus::cli::addTrainContrastiveCommand (app);
    ictus::cli::addTrainDiffusionCommand (app);
    ictus::cli::addTrainBeatsCommand (app);
    ictus::cli::addAttachBeatsCommand (app);
    ictus::cli::addEvaluateCommand (app);
    try
    {
        app.parse (argc, argv);
    }
    catch (const CLI::ParseError& e)
    {
        if (e.get_exit_code() != 0 && app.get_subcommands().empty() && argc > 1 && argv[1][0] != '-')
        {
            std::fprintf (stderr, "error: unknown command '%s' (ictus --help lists the commands)\n", argv[1]);
            return 2;
        }
        if (e.get_exit_code() != 0)
        {
            std::fprintf (stderr, "error: %s\n", e.what());
            return e.get_exit_code();
        }
        return app.exit (e);
    }
    catch (const std::exception& e)
    {
        std::fprintf (stderr, "error: %s\n", e.what());
        return 1;
    }
    return 0;
}
