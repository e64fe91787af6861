// ictus: train, evaluate, generate, import, make synthetic data. Every subcommand is a thin layer over the engine.
#include "commands/Commands.h"
#include "ictus/Error.h"
#include "support/FfmpegLog.h"
#include "support/Interrupt.h"

#include <cstdio>
#include <exception>
#include <string>

int main (int argc, char** argv)
{
    std::setvbuf (stdout, nullptr, _IOLBF, 0); // progress lines appear at once in logs, too
    CLI::App app { "Ictus: music in, orchestral conductor motion out (Diffusion-Conductor)", "ictus" };
    app.require_subcommand (1);
    app.fallthrough(); // --verbose may come after the command
    bool verbose = false;
    app.add_flag ("--verbose", verbose,
                  "Every message of FFmpeg's decoders and encoders, warnings too (default: each kind of error once, "
                  "with a count)");
    ictus::cli::installFfmpegLog (&verbose);
    ictus::cli::installCleanupOnInterrupt(); // training commands put their own in place (save, then stop)
    ictus::cli::addGenerateCommand (app);
    ictus::cli::addRenderCommand (app);
    ictus::cli::addBeatsCommand (app);
    ictus::cli::addImportCommand (app);
    ictus::cli::addInfoCommand (app);
    ictus::cli::addStripCommand (app);
    ictus::cli::addSynthDataCommand (app);
    ictus::cli::addTrainContrastiveCommand (app);
    ictus::cli::addTrainDiffusionCommand (app);
    ictus::cli::addTrainBeatsCommand (app);
    ictus::cli::addDistillCommand (app);
    ictus::cli::addAttachBeatsCommand (app);
    ictus::cli::addEvaluateCommand (app);
    ictus::cli::addLaunchCommand (app);
    struct Summary
    {
        ~Summary() { ictus::cli::printFfmpegLogSummary(); }
    } summary; // each kind of FFmpeg message once, then how often it came
    try
    {
        app.parse (argc, argv);
    }
    catch (const CLI::RuntimeError& e)
    {
        return e.get_exit_code(); // a command's exit status (launch: its processes' first failure), already reported
    }
    catch (const CLI::ParseError& e)
    {
        if (e.get_exit_code() != 0 && app.get_subcommands().empty() && argc > 1 && argv[1][0] != '-')
        {
            std::fprintf (stderr, "error: unknown command '%s' (ictus --help lists the commands)\n", argv[1]);
            return 2;
        }
        if (e.get_exit_code() != 0 && argc > 1 && std::string (argv[1]) == "launch"
            && std::string (e.what()).find ("not expected") != std::string::npos)
        {
            std::fprintf (stderr,
                          "error: %s (the training command and its options go after --: ictus launch --nproc 2 "
                          "-- train-diffusion --data ...)\n",
                          e.what());
            return e.get_exit_code();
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
