#include "CliTestSupport.h"
#include "ictus/Conductor.h"
#include "TestSupport.h"
#include "core/NpyTensor.h"
#include "data/BeatFile.h"
#include "data/Skeleton.h"
#include "metrics/Metrics.h"
#include "models/Checkpoint.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>

namespace fs = std::filesystem;
using namespace ictus;
using test::expectCleanError;
using test::runIctus;

namespace
{
const char* const tinyDenoiser = " --layers 1 --positions 120 --window 2 --batch 2 --workers 1 --threads 1 --log-every "
                                 "1 --val-every 2 --val-batches 1";

std::string trainContrastive (const std::string& data, const std::string& out)
{
    return "train-contrastive --data " + data + " --out " + out
           + " --steps 4 --batch 2 --window 6 --clip-seconds 2 --threads 1 --workers 1";
}

/** Expects two checkpoints to hold the same tensors (those whose names start with prefix; at least one), equal. */
void expectSameTensors (const std::string& a, const std::string& b, const std::string& prefix = {})
{
    const auto named = [&] (const std::string& path)
    {
        std::map<std::string, torch::Tensor> tensors;
        for (const auto& [name, value] : loadCheckpoint (path).tensors)
            if (name.rfind (prefix, 0) == 0)
                tensors[name] = value;
        return tensors;
    };
    const auto first = named (a), second = named (b);
    ASSERT_FALSE (first.empty()) << prefix;
    ASSERT_EQ (first.size(), second.size());
    for (const auto& [name, value] : first)
        EXPECT_TRUE (second.count (name) > 0 && torch::equal (value, second.at (name))) << name;
}

/** A tiny dataset, its contrastive stage and a one-step diffusion model first.ictus in dir; returns the options
    further train-diffusion runs there share (empty when a stage failed). */
std::string trainFirstDiffusion (const std::string& dir)
{
    test::writeTinyDataset (dir + "/data", 3, 1, 1, 6);
    const auto common = " --data " + dir + "/data --steps 1" + tinyDenoiser;
    if (runIctus (trainContrastive (dir + "/data", dir + "/m2snet.ictus")).exitCode != 0
        || runIctus ("train-diffusion" + common + " --music-encoder " + dir + "/m2snet.ictus --out " + dir
                     + "/first.ictus")
                   .exitCode
               != 0)
        return {};
    return common;
}
} // namespace

TEST (Cli, HelpListsEverySubcommandAndEachHasHelp)
{
    const auto top = runIctus ("--help");
    EXPECT_EQ (top.exitCode, 0);
    for (auto command : { "train-contrastive", "train-diffusion", "evaluate", "generate", "import", "info", "strip",
                          "synth-data", "train-beats", "attach-beats", "beats", "launch", "distill", "render" })
    {
        EXPECT_NE (top.out.find (command), std::string::npos) << command;
        const auto help = runIctus (std::string (command) + " --help");
        EXPECT_EQ (help.exitCode, 0) << command;
        EXPECT_NE (help.out.find ("--"), std::string::npos) << command;
    }
    const auto contrastive = runIctus ("train-contrastive --help").out; // the defaults it shows are the ones it uses
    for (auto shown :
         { "--lr FLOAT:POSITIVE=0.001 ", "--batch INT:POSITIVE=10 ", "--window FLOAT:POSITIVE=30 ", "--clip FLOAT=0 " })
        EXPECT_NE (contrastive.find (shown), std::string::npos) << shown << "\n" << contrastive;
}

TEST (Cli, BadInputGivesOneErrorLineAndNonZeroExit)
{
    const auto dir = test::tempDir ("cli-bad");
    expectCleanError (runIctus ("generate --audio " + dir + "/missing.wav --out " + dir + "/o"), "missing.wav");
    std::ofstream (dir + "/noise.wav") << "this is not audio";
    std::ofstream (dir + "/fake.ictus") << "not a checkpoint";
    expectCleanError (
        runIctus ("generate --audio " + dir + "/noise.wav --model " + dir + "/fake.ictus --out " + dir + "/o"),
        "fake.ictus");
    expectCleanError (runIctus ("info " + dir + "/fake.ictus"), "fake.ictus");
    fs::create_directories (dir + "/empty");
    expectCleanError (runIctus ("train-diffusion --data " + dir + "/empty --out " + dir + "/m.ictus --music-encoder "
                                + dir + "/fake.ictus"),
                      "");
    expectCleanError (runIctus ("train-contrastive --data " + dir + "/empty --out " + dir + "/m.ictus --device cuda"),
                      "--device cuda");
    expectCleanError (runIctus ("frobnicate"), "frobnicate");
    // Ranges and values as a person writes them, never the largest double in full or six zeros.
    expectCleanError (runIctus ("generate --audio " + dir + "/noise.wav --out " + dir + "/o --duration -1"),
                      "--duration: must be 0 or more, got -1");
    expectCleanError (runIctus ("generate --audio " + dir + "/noise.wav --out " + dir + "/o --steps 0"),
                      "--steps: must be from 1 to 1000, got 0");
    expectCleanError (runIctus ("generate --audio " + dir + "/noise.wav --out " + dir + "/o --eta 1.5"),
                      "must be from 0 to 1, got 1.5");
    expectCleanError (runIctus ("generate --audio " + dir + "/noise.wav --out " + dir + "/o --start x"),
                      "must be a number, got 'x'");
    expectCleanError (runIctus ("train-diffusion --data " + dir + "/empty --out " + dir + "/m.ictus --lr 0"),
                      "--lr: must be positive, got 0");
    EXPECT_FALSE (fs::exists (dir + "/o"));
    EXPECT_FALSE (fs::exists (dir + "/m.ictus"));
}

TEST (Cli, TrainsBothStagesEvaluatesAndGeneratesEndToEnd)
{
    const auto dir = test::tempDir ("cli-e2e");
    test::writeTinyDataset (dir + "/data", 4, 1, 2, 8);
    const auto contrastive = runIctus (trainContrastive (dir + "/data", dir + "/m2snet.ictus"));
    ASSERT_EQ (contrastive.exitCode, 0) << contrastive.err;
    EXPECT_NE (contrastive.out.find ("hard"), std::string::npos) << contrastive.out;
    const auto training = loadCheckpoint (dir + "/m2snet.ictus").metadata["training"];
    EXPECT_EQ (training["recipe"]["epochs"], 0) << "a run of --steps records no epochs it did not run: " << training;
    EXPECT_EQ (training["recipe"]["seed"], training["seed"]) << training;
    const auto diffusion = runIctus ("train-diffusion --data " + dir + "/data --music-encoder " + dir
                                     + "/m2snet.ictus --out " + dir + "/dc.ictus --steps 4" + tinyDenoiser);
    ASSERT_EQ (diffusion.exitCode, 0) << diffusion.err;
    EXPECT_TRUE (fs::exists (dir + "/dc.ictus.log.jsonl"));
    const auto intoNewFolder =
        runIctus ("train-diffusion --data " + dir + "/data --music-encoder " + dir + "/m2snet.ictus --out " + dir
                  + "/runs/one/dc.ictus --steps 1" + tinyDenoiser);
    EXPECT_EQ (intoNewFolder.exitCode, 0) << intoNewFolder.err;
    EXPECT_TRUE (fs::exists (dir + "/runs/one/dc.ictus")) << "--out's folder made, as generate's is";
    const auto wrongKind = runIctus ("generate --audio x --model " + dir + "/m2snet.ictus --out " + dir + "/g");
    EXPECT_NE (wrongKind.exitCode, 0);

    const auto eval = runIctus (
        "evaluate --data " + dir + "/data --model " + dir + "/dc.ictus --features " + dir
        + "/m2snet.ictus --steps 2 --json " + dir + "/results/eval.json --report " + dir + "/report.html --log " + dir
        + "/dc.ictus.log.jsonl --threads 1 --smooth --fgd-floor 3 --motions " + dir + "/motions");
    ASSERT_EQ (eval.exitCode, 0) << eval.err;
    for (auto folder : { "0-ground-truth", "3-dc-diffusion-conductor", "4-dc-diffusion-conductor-smoothed-limbs-held" })
        for (auto clip : { "0", "1" })
            EXPECT_TRUE (fs::exists (dir + "/motions/" + folder + "/" + clip + ".npy")) << folder << " " << clip;
    EXPECT_EQ (readNpy (dir + "/motions/0-ground-truth/1.npy", false).toFloats(),
               readNpy (dir + "/data/test/1/motion.npy", false).toFloats())
        << "the ground truth row is the clip's own motion";
    for (auto row : { "ground truth", "mean pose", "random other clip", "dc", "dc (diffusion-conductor) smoothed" })
        EXPECT_NE (eval.out.find (row), std::string::npos) << row << "\n" << eval.out;
    const auto evalJson = nlohmann::json::parse (std::ifstream (dir + "/results/eval.json")); // its folder made
    const auto systems = evalJson["systems"];
    ASSERT_TRUE (evalJson.contains ("fgd_floor")) << "5 train and val clips can be drawn as 2";
    EXPECT_EQ (evalJson["fgd_floor"]["draws"], 3);
    EXPECT_GT (evalJson["fgd_floor"]["min"].get<double>(), 0.0);
    EXPECT_LE (evalJson["fgd_floor"]["min"].get<double>(), evalJson["fgd_floor"]["mean"].get<double>());
    EXPECT_NE (eval.out.find ("FGD of other ground-truth clips (3 draws of 2 from 5)"), std::string::npos) << eval.out;
    ASSERT_EQ (systems.size(), 5u);
    EXPECT_EQ (systems[2]["name"], "random other clip") << "train and val hold enough clips for the 2 test clips";
    EXPECT_EQ (systems[3]["metrics"]["guidance"].get<double>(), double (suggestedGuidance))
        << "guided by default, as generate guides it";
    EXPECT_EQ (systems[4]["metrics"]["guidance"].get<double>(), double (suggestedGuidance));
    EXPECT_GT (systems[2]["metrics"]["fgd"].get<double>(), 1e-6)
        << "other pieces' motions, not the test clips swapped (FGD 0)";
    const auto sameSplit = runIctus ("evaluate --data " + dir + "/data --split train --features " + dir
                                     + "/m2snet.ictus --threads 1 --fgd-floor 3 --json " + dir + "/train.json");
    ASSERT_EQ (sameSplit.exitCode, 0) << sameSplit.err;
    const auto trainJson = nlohmann::json::parse (std::ifstream (dir + "/train.json"));
    EXPECT_EQ (trainJson["systems"][2]["name"], "random other clip (same split)")
        << "val and test hold 3 clips, fewer than train's 4";
    EXPECT_FALSE (trainJson.contains ("fgd_floor")) << "no floor from fewer clips than evaluated";
    EXPECT_NE (sameSplit.err.find ("warning: --fgd-floor: no floor: the other splits hold 3 clips, fewer than the 4"),
               std::string::npos)
        << sameSplit.err;
    EXPECT_NE (eval.err.find ("warning: --fgd-floor 3: its 5-95 % come from under 20 draws"), std::string::npos)
        << eval.err;
    EXPECT_LT (systems[4]["metrics"]["jitter"].get<double>(), 0.5 * systems[3]["metrics"]["jitter"].get<double>())
        << "the smoothed copy of a barely trained model's noisy motion";
    const auto html = test::fileText (dir + "/report.html");
    EXPECT_NE (html.find ("<canvas"), std::string::npos) << "plots drawn by the page's script";
    EXPECT_NE (html.find ("class='sortable'"), std::string::npos);
    const auto paper = runIctus ("evaluate --data " + dir + "/data --model " + dir + "/dc.ictus --features " + dir
                                 + "/m2snet.ictus --steps 1 --protocol paper --threads 1");
    EXPECT_EQ (paper.exitCode, 0) << paper.err;
    // A test split with a folder that is not a clip is refused, naming it, unless asked to evaluate the others.
    test::writeTinyDataset (dir + "/broken", 2, 1, 3, 4);
    fs::remove (dir + "/broken/test/1/motion.npy");
    const auto evaluateBroken = "evaluate --data " + dir + "/broken --model " + dir + "/dc.ictus --features " + dir
                                + "/m2snet.ictus --steps 1 --threads 1";
    expectCleanError (runIctus (evaluateBroken), "1 folder of " + dir + "/broken/test cannot be evaluated");
    const auto skipping = runIctus (evaluateBroken + " --skip-bad-clips --json " + dir + "/broken.json --report " + dir
                                    + "/broken.html --seed 7");
    ASSERT_EQ (skipping.exitCode, 0) << skipping.err;
    EXPECT_NE (skipping.err.find ("warning: not evaluated: " + dir + "/broken/test/1/motion.npy"), std::string::npos)
        << skipping.err;
    const auto brokenJson = nlohmann::json::parse (std::ifstream (dir + "/broken.json"));
    EXPECT_EQ (brokenJson["clips"], 2);
    EXPECT_EQ (brokenJson["skipped_clips"].size(), 1u);
    EXPECT_EQ (brokenJson["systems"][3]["model"]["file"], dir + "/dc.ictus") << "which model made the figures";
    EXPECT_EQ (brokenJson["systems"][3]["model"]["sha256"].get<std::string>().size(), 64u);
    EXPECT_NE (skipping.out.find (dir + "/broken/test: 2 clips, corrected protocol, seed 7"), std::string::npos)
        << skipping.out;
    const auto brokenHtml = test::fileText (dir + "/broken.html");
    EXPECT_NE (brokenHtml.find (", seed 7."), std::string::npos) << "the report says what its figures were drawn with";
    EXPECT_NE (brokenHtml.find (dir + "/dc.ictus (sha256 <code>"
                                + brokenJson["systems"][3]["model"]["sha256"].get<std::string>()),
               std::string::npos);
    EXPECT_NE (brokenHtml.find ("Not evaluated: 1 of the split's folders"), std::string::npos);
    expectCleanError (runIctus (evaluateBroken + " --skip-bad-clips --clips 1"), "need at least 2 clips");
    const auto wrongFeatures = runIctus ("evaluate --data " + dir + "/data --model " + dir + "/dc.ictus --features "
                                         + dir + "/dc.ictus --steps 1");
    EXPECT_NE (wrongFeatures.exitCode, 0);
    EXPECT_EQ (wrongFeatures.err.find ("clips"), std::string::npos)
        << "refused before generating: " << wrongFeatures.err;

    const auto distilledGuided = runIctus ("evaluate --data " + dir + "/data --model " + dir + "/dc.ictus --baseline "
                                           + test::repoPath ("resources/models/default.ictus") + " --features " + dir
                                           + "/m2snet.ictus --steps 1 --guidance 1.5");
    expectCleanError (distilledGuided, "folded into its weights");
    EXPECT_EQ (distilledGuided.err.find ("clips"), std::string::npos) << "refused before dc.ictus generated";
    const auto distilledInterval = runIctus ("evaluate --data " + dir + "/data --model " + dir + "/dc.ictus --baseline "
                                             + test::repoPath ("resources/models/default.ictus") + " --features " + dir
                                             + "/m2snet.ictus --steps 1 --guidance-interval 0 0.5");
    expectCleanError (distilledInterval, "a guidance interval needs a model trained for guidance");
    EXPECT_EQ (distilledInterval.err.find ("clips"), std::string::npos) << "refused before dc.ictus generated";
    const auto unmakeable = runIctus ("evaluate --data " + dir + "/data --model " + dir + "/dc.ictus --features " + dir
                                      + "/m2snet.ictus --json /proc/ictus-none/eval.json");
    expectCleanError (unmakeable, "the output folder"); // cannot be made (root), or /proc cannot be written in
    EXPECT_NE (unmakeable.err.find ("/proc"), std::string::npos) << unmakeable.err;
    EXPECT_EQ (unmakeable.out.find ("ground truth"), std::string::npos) << "refused before the evaluation";
    expectCleanError (runIctus ("evaluate --data " + dir + "/data --features " + dir
                                + "/m2snet.ictus --protocol paper --fgd-floor 2"),
                      "--fgd-floor");

    test::writeClickWav (dir + "/clicks.wav", 3.0, 120.0);
    const auto gen = runIctus ("generate --audio " + dir + "/clicks.wav --model " + dir + "/dc.ictus --out " + dir
                               + "/g --steps 2 --gltf --mp4 --report --width 160 --height 120 --threads 1");
    ASSERT_EQ (gen.exitCode, 0) << gen.err;
    for (auto ext : { ".npy", ".json", ".glb", ".mp4", ".report.html", ".beats.svg" })
        EXPECT_TRUE (fs::exists (dir + "/g/clicks" + ext)) << ext;
    EXPECT_NE (gen.out.find ("beat consistency music->motion"), std::string::npos) << gen.out;
    test::writeClickWav (dir + "/blip.wav", 0.1, 120.0); // 3 frames of motion: no beat to compare
    const auto blip = runIctus ("generate --audio " + dir + "/blip.wav --model " + dir + "/dc.ictus --out " + dir
                                + "/g --steps 1 --report --threads 1");
    ASSERT_EQ (blip.exitCode, 0) << blip.err;
    EXPECT_NE (blip.out.find ("beat consistency not measurable: too few beats in 3 frames"), std::string::npos)
        << blip.out;
    EXPECT_EQ (blip.out.find ("nan"), std::string::npos) << blip.out;
    const auto madeBy = nlohmann::json::parse (std::ifstream (dir + "/g/clicks.json"))["made_by"];
    EXPECT_EQ (madeBy["model_file"], "dc.ictus") << "the motion file says what made it";
    EXPECT_EQ (madeBy["model_sha256"].get<std::string>().size(), 64u);
    EXPECT_EQ (madeBy["steps"], 2);
    EXPECT_EQ (madeBy["seed"], 0);
    EXPECT_EQ (madeBy["audio"], "clicks.wav");
    EXPECT_EQ (runIctus ("render --motion " + dir + "/g/clicks.json --out " + dir + "/g/again.csv").exitCode, 0)
        << "and reads back";
    const auto interval = runIctus ("generate --audio " + dir + "/clicks.wav --model " + dir + "/dc.ictus --out " + dir
                                    + "/gi --steps 4 --guidance-interval 0 0.5 --threads 1");
    EXPECT_EQ (interval.exitCode, 0) << interval.err;
    const auto generateDc = [&] (const std::string& options) {
        return runIctus ("generate --audio " + dir + "/clicks.wav --model " + dir + "/dc.ictus --out " + dir + options);
    };
    const auto arm = generateDc ("/ga --steps 4 --guidance-interval 0 0.5 --always-guided 7 9 --threads 1");
    ASSERT_EQ (arm.exitCode, 0) << arm.err;
    const auto armMadeBy = nlohmann::json::parse (std::ifstream (dir + "/ga/clicks.json"))["made_by"];
    EXPECT_EQ (armMadeBy["guidance_interval"], nlohmann::json ({ 0.0, 0.5 }));
    EXPECT_EQ (armMadeBy["always_guided"], nlohmann::json ({ 7, 9 }));
    EXPECT_FALSE (madeBy.contains ("always_guided")) << "written only when given";
    expectCleanError (generateDc ("/gb --always-guided 7 9"),
                      "always-guided keypoints change nothing when every step is guided");
    expectCleanError (generateDc ("/gb --always-guided 13"), "--always-guided");
    expectCleanError (generateDc ("/gb --guidance-interval 0.6 0.4"), "guidance interval");
    expectCleanError (generateDc ("/go --overlap 100000"), "overlap");
    char guided[32];
    std::snprintf (guided, sizeof (guided), "guidance %g,", double (suggestedGuidance));
    EXPECT_NE (gen.out.find (guided), std::string::npos) << "a model trained for guidance is guided by default\n"
                                                         << gen.out;
    std::ifstream svg (dir + "/g/clicks.beats.svg");
    const std::string timeline ((std::istreambuf_iterator<char> (svg)), std::istreambuf_iterator<char>());
    EXPECT_EQ (timeline.rfind ("<svg xmlns", 0), 0u) << "a standalone SVG file";
    EXPECT_NE (timeline.find ("music beats"), std::string::npos);
    const auto part = runIctus ("generate --audio " + dir + "/clicks.wav --model " + dir + "/dc.ictus --out " + dir
                                + "/part --steps 2 --start 1 --duration 1.5 --threads 1");
    ASSERT_EQ (part.exitCode, 0) << part.err;
    EXPECT_NE (part.out.find ("(45 frames, 1.5 s)"), std::string::npos) << part.out;
    EXPECT_EQ (part.err.find ("warning"), std::string::npos) << "the excerpt lies within the audio: " << part.err;
    const auto shortOne = runIctus ("generate --audio " + dir + "/clicks.wav --model " + dir + "/dc.ictus --out " + dir
                                    + "/short --steps 2 --start 1 --duration 10 --threads 1");
    ASSERT_EQ (shortOne.exitCode, 0) << shortOne.err;
    EXPECT_NE (shortOne.err.find ("ends at 3 s, before the 11 s asked for: only its 2 s from --start 1 are used"),
               std::string::npos)
        << shortOne.err;
    EXPECT_EQ (std::count (shortOne.err.begin(), shortOne.err.end(), '\n'),
               1 + std::count (part.err.begin(), part.err.end(), '\n'))
        << "one warning line";
    const auto raw = runIctus ("generate --audio " + dir + "/clicks.wav --model " + dir + "/dc.ictus --out " + dir
                               + "/raw --steps 2 --start 1 --duration 1.5 --threads 1 --no-smooth --no-hold-limbs");
    ASSERT_EQ (raw.exitCode, 0) << raw.err;
    const auto shown = readNpyTensor (dir + "/part/clicks.npy"), sampled = readNpyTensor (dir + "/raw/clicks.npy");
    EXPECT_LT (motionJitter ({ shown }), 0.5 * motionJitter ({ sampled }))
        << "generate smooths by default, --no-smooth keeps the raw samples";
    auto upperArm = [] (const torch::Tensor& m)
    { return (m.select (1, skeleton::leftElbow) - m.select (1, skeleton::leftShoulder)).norm (2, 1); };
    const double heldSpread = upperArm (shown).std().item<double>(),
                 sampledSpread = upperArm (sampled).std().item<double>();
    EXPECT_LT (heldSpread, 0.01 * sampledSpread)
        << "limbs held at their mean length by default; the raw samples' arm lengths vary";
    expectCleanError (runIctus ("generate --audio " + dir + "/clicks.wav --model " + dir + "/dc.ictus --out " + dir
                                + "/late --start 5"),
                      "nothing to conduct");
    ASSERT_EQ (runIctus ("strip " + dir + "/dc.ictus --out " + dir + "/dc-lite.ictus").exitCode, 0);
    EXPECT_TRUE (loadCheckpoint (dir + "/dc-lite.ictus").blobs.empty());
    EXPECT_FALSE (loadCheckpoint (dir + "/dc.ictus").blobs.empty());
    expectSameTensors (dir + "/dc.ictus", dir + "/dc-lite.ictus");
    expectCleanError (runIctus ("strip " + dir + "/dc.ictus --out " + dir + "/dc-raw.ictus --raw-weights"),
                      "no raw weights");
    const auto info = runIctus ("info " + dir + "/dc.ictus");
    EXPECT_EQ (info.exitCode, 0);
    EXPECT_NE (info.out.find ("diffusion-conductor"), std::string::npos);
}

TEST (Cli, ResumedRunOrKeptCheckpointEndsWithTheSameWeightsAsAnUninterruptedOne)
{
    const auto dir = test::tempDir ("cli-resume");
    test::writeTinyDataset (dir + "/data", 3, 1, 1, 6);
    ASSERT_EQ (runIctus (trainContrastive (dir + "/data", dir + "/m2snet.ictus")).exitCode, 0);
    const auto common = " --data " + dir + "/data --music-encoder " + dir + "/m2snet.ictus --ema 0.9" + tinyDenoiser;
    ASSERT_EQ (
        runIctus ("train-diffusion" + common + " --out " + dir + "/whole.ictus --steps 6 --keep-every 3").exitCode, 0);
    ASSERT_EQ (runIctus ("train-diffusion" + common + " --out " + dir + "/parts.ictus --steps 3").exitCode, 0);
    const auto resumed = runIctus ("train-diffusion" + common + " --out " + dir + "/parts.ictus --steps 6 --resume");
    ASSERT_EQ (resumed.exitCode, 0) << resumed.err;
    EXPECT_NE (resumed.out.find ("resumed"), std::string::npos);
    expectSameTensors (dir + "/whole.ictus", dir + "/parts.ictus");

    // A resume that would not continue the run is refused, naming why; so is starting over on a run by mistake.
    const auto before = fs::last_write_time (dir + "/parts.ictus");
    const auto otherRate =
        runIctus ("train-diffusion" + common + " --out " + dir + "/parts.ictus --steps 8 --resume --lr 1e-3");
    expectCleanError (
        otherRate, "--resume would not continue this run (the learning rate at step 6: 0.0002 in the run, 0.001 now");
    EXPECT_EQ (otherRate.out.find (" clips, "), std::string::npos)
        << "refused before reading the data: " << otherRate.out;
    expectCleanError (runIctus ("train-diffusion" + common + " --out " + dir + "/parts.ictus --steps 4 --resume"),
                      "steps: the run has made 6, more than the 4 asked");
    expectCleanError (runIctus ("train-diffusion" + common + " --out " + dir + "/parts.ictus --steps 8"),
                      "parts.ictus: holds a run already: --resume continues it");
    EXPECT_EQ (fs::last_write_time (dir + "/parts.ictus"), before) << "the run as it was";
    const auto intoDecay = runIctus ("train-diffusion" + common + " --out " + dir
                                     + "/parts.ictus --steps 8 --resume --lr-decay-from 6 --lr-final 1e-5");
    EXPECT_EQ (intoDecay.exitCode, 0) << "a constant run resumed into a decay: " << intoDecay.err;
    EXPECT_NE (intoDecay.err.find ("warning: resuming with an option changed: lr_decay_from: -1 in the run, 6 now"),
               std::string::npos)
        << intoDecay.err;
    expectCleanError (runIctus ("train-diffusion" + common + " --out " + dir + "/parts.ictus --steps 10 --resume"),
                      "the learning rate at step 8: 0.00001 in the run, 0.0002 now"); // the decay dropped
    const auto fresh = runIctus ("train-diffusion" + common + " --out " + dir + "/fresh.ictus --steps 1 --resume");
    EXPECT_NE (fresh.out.find ("nothing to resume in " + dir + "/fresh.ictus: a new run"), std::string::npos)
        << fresh.out;

    // --keep-every keeps complete checkpoints of its steps: one resumes to the same weights too.
    for (int step = 1; step <= 6; ++step)
        EXPECT_EQ (fs::exists (dir + "/whole.step" + std::to_string (step) + ".ictus"), step % 3 == 0)
            << "step " << step;
    EXPECT_NE (runIctus ("info " + dir + "/whole.step3.ictus").out.find ("\"step\": 3,"), std::string::npos);
    fs::copy_file (dir + "/whole.step3.ictus", dir + "/kept.ictus");
    ASSERT_EQ (runIctus ("train-diffusion" + common + " --out " + dir + "/kept.ictus --steps 6 --resume").exitCode, 0);
    expectSameTensors (dir + "/whole.ictus", dir + "/kept.ictus");
    expectSameTensors (dir + "/whole.ictus", dir + "/whole.step6.ictus");

    // The raw weights kept for --resume can replace the averaged ones in an inference copy.
    ASSERT_EQ (runIctus ("strip " + dir + "/whole.ictus --out " + dir + "/raw.ictus --raw-weights").exitCode, 0);
    const auto averaged = loadCheckpoint (dir + "/whole.ictus"), raw = loadCheckpoint (dir + "/raw.ictus");
    EXPECT_FALSE (
        torch::equal (raw.tensor ("denoiser.joint_embed.weight"), averaged.tensor ("denoiser.joint_embed.weight")));
    EXPECT_TRUE (torch::equal (raw.tensor ("music_encoder.conv1.0.conv2d_layer.0.weight"),
                               averaged.tensor ("music_encoder.conv1.0.conv2d_layer.0.weight")))
        << "the frozen encoder is not averaged";
}

TEST (Cli, DistilsAModelIntoFewStepStudentsThatGenerateWithTheirOwnScheduleAndResume)
{
    const auto dir = test::tempDir ("cli-distill");
    const auto common = trainFirstDiffusion (dir);
    ASSERT_FALSE (common.empty());
    const auto distill =
        "distill --data " + dir + "/data --model " + dir
        + "/first.ictus --rounds 2 --round-steps 2,1 --student-steps 2 --batch 2 --workers 1 --threads 1 "
          "--log-every 1 --val-every 2 --val-batches 1 --guidance-interval 0 0.6 --always-guided 7 9 --out ";
    const auto run = runIctus (distill + dir + "/fast.ictus");
    ASSERT_EQ (run.exitCode, 0) << run.err;
    EXPECT_NE (run.out.find ("round 2 of 2: 2 steps from a teacher of 4"), std::string::npos) << run.out;
    EXPECT_NE (run.out.find ("(guidance 2, guided at t / T in [0, 0.6], keypoints 7 9 at every step)"),
               std::string::npos)
        << run.out;
    // each round's student is kept (rounds of 2 and 1 steps: at steps 2 and 3), a model with its own schedule,
    // guidance folded in, its teacher named
    EXPECT_TRUE (fs::exists (dir + "/fast.step3.ictus"));
    EXPECT_FALSE (fs::exists (dir + "/fast.step1.ictus"));
    for (const auto& [file, steps] : std::map<std::string, std::size_t> { { "fast.step2", 4 }, { "fast", 2 } })
    {
        const auto config = loadCheckpoint (dir + "/" + file + ".ictus").config;
        ASSERT_TRUE (config.contains ("distilled")) << file;
        EXPECT_EQ (config["distilled"]["timesteps"].size(), steps) << file;
        EXPECT_EQ (config["distilled"]["teacher"], "first.ictus");
        EXPECT_EQ (config["distilled"]["guidance_interval"], nlohmann::json ({ 0.0, 0.6 })) << file;
        EXPECT_EQ (config["distilled"]["always_guided"], nlohmann::json ({ 7, 9 })) << file;
        EXPECT_FALSE (config["guidance_trained"].get<bool>()) << "one call a step";
    }
    test::writeClickWav (dir + "/clicks.wav", 3.0, 120.0);
    const auto generate = "generate --audio " + dir + "/clicks.wav --model " + dir + "/fast.ictus --out " + dir + "/g";
    const auto own = runIctus (generate);
    ASSERT_EQ (own.exitCode, 0) << own.err;
    EXPECT_NE (own.out.find ("2 steps, guidance 2 (in its weights, at t / T in [0, 0.6] and keypoints 7 9 at every "
                             "step)"),
               std::string::npos)
        << own.out;
    EXPECT_NE (runIctus (generate + " --steps 5").out.find ("5 steps"), std::string::npos);
    EXPECT_NE (runIctus ("generate --audio " + dir + "/clicks.wav --model " + dir + "/first.ictus --out " + dir + "/g")
                   .out.find ("50 steps, guidance 2"),
               std::string::npos)
        << "a model that is not distilled: as before";

    // resumed at a round's end, the next round is taught by the student kept there: the same weights
    fs::copy_file (dir + "/fast.step2.ictus", dir + "/parts.ictus");
    fs::copy_file (dir + "/fast.step2.ictus", dir + "/parts.step2.ictus");
    const auto resumed = runIctus (distill + dir + "/parts.ictus --resume");
    ASSERT_EQ (resumed.exitCode, 0) << resumed.err;
    expectSameTensors (dir + "/fast.ictus", dir + "/parts.ictus", "denoiser.");

    const auto otherArm = runIctus (distill + dir + "/parts.ictus --resume --always-guided 10");
    expectCleanError (otherArm, "--resume would not continue this run (always_guided: [7,9] in the run, [7,9,10] now");
    expectCleanError (runIctus ("distill --data " + dir + "/data --model " + dir
                                + "/first.ictus --always-guided 9 --out " + dir + "/x.ictus"),
                      "--always-guided: every step is guided already");
    expectCleanError (runIctus (distill + dir + "/x.ictus --steps 3"), "--rounds x --round-steps");
    expectCleanError (runIctus (distill + dir + "/x.ictus --ema 0.9"), "moving average");
    expectCleanError (runIctus (distill + dir + "/x.ictus --round-steps 1,1,1"), "one for each of the 2 rounds");
    expectCleanError (runIctus ("distill --data " + dir + "/data --model " + dir + "/fast.ictus --out " + dir + "/x.ictus"),
                      "itself distilled");

    // a distilled model is converted into the split stylization in one round at its own steps and guidance
    const auto convert = "distill --data " + dir
                         + "/data --split-stylization --round-steps 2 --batch 2 --workers 1 "
                           "--threads 1 --log-every 1 --val-every 2 --val-batches 1 --model "
                         + dir;
    const auto converted = runIctus (convert + "/fast.ictus --out " + dir + "/split.ictus");
    ASSERT_EQ (converted.exitCode, 0) << converted.err;
    EXPECT_NE (converted.out.find ("one round: the split stylization learns the 2 steps"), std::string::npos)
        << converted.out;
    const auto split = loadCheckpoint (dir + "/split.ictus").config, fast = loadCheckpoint (dir + "/fast.ictus").config;
    EXPECT_EQ (split["denoiser"]["stylization"], "split");
    EXPECT_EQ (fast["denoiser"]["stylization"], "per_frame");
    EXPECT_EQ (split["distilled"]["timesteps"], fast["distilled"]["timesteps"]);
    EXPECT_EQ (split["distilled"]["guidance"], fast["distilled"]["guidance"]);
    EXPECT_EQ (split["distilled"]["guidance_interval"], fast["distilled"]["guidance_interval"]);
    EXPECT_EQ (split["distilled"]["always_guided"], fast["distilled"]["always_guided"]);
    EXPECT_EQ (split["distilled"]["teacher"], "fast.ictus");
    const auto splitRun = runIctus (generate.substr (0, generate.find (" --model ")) + " --model " + dir
                                    + "/split.ictus --out " + dir + "/g");
    ASSERT_EQ (splitRun.exitCode, 0) << splitRun.err;
    EXPECT_NE (splitRun.out.find ("2 steps, guidance 2 (in its weights, at t / T in [0, 0.6] and keypoints 7 9"),
               std::string::npos)
        << splitRun.out;
    expectCleanError (runIctus (convert + "/fast.ictus --out " + dir + "/x.ictus --rounds 2"), "keeps its own steps");
    expectCleanError (
        runIctus (convert + "/fast.ictus --out " + dir + "/x.ictus --guidance-interval 0 0.5 --always-guided 9"),
        "--always-guided)");
    expectCleanError (runIctus (convert + "/split.ictus --out " + dir + "/x.ictus"), "split stylization already");
}

TEST (Cli, TheLearningRateHoldsThenFallsLinearlyToTheFinalRateAtTheLastStep)
{
    const auto dir = test::tempDir ("cli-lr");
    test::writeTinyDataset (dir + "/data", 3, 1, 1, 6);
    ASSERT_EQ (runIctus (trainContrastive (dir + "/data", dir + "/m2snet.ictus")).exitCode, 0);
    const auto common = " --data " + dir + "/data --music-encoder " + dir + "/m2snet.ictus --out " + dir
                        + "/dc.ictus --steps 6 --lr 1e-3" + tinyDenoiser;
    const auto late = runIctus ("train-diffusion" + common + " --lr-decay-from 6");
    expectCleanError (late, "--lr-decay-from 6");
    ASSERT_EQ (runIctus ("train-diffusion" + common + " --lr-decay-from 2 --lr-final 2e-4").exitCode, 0);
    std::ifstream log (dir + "/dc.ictus.log.jsonl");
    std::map<int, double> rates;
    for (std::string line; std::getline (log, line);)
        if (const auto record = nlohmann::json::parse (line); record.contains ("lr"))
            rates[record["step"].get<int>()] = record["lr"].get<double>();
    ASSERT_EQ (rates.size(), 6u);
    for (const auto& [step, rate] : rates)
        EXPECT_NEAR (rate, step <= 2 ? 1e-3 : 1e-3 - 8e-4 * (step - 2) / 4.0, 1e-12) << "step " << step;
}

TEST (Cli, LogsTheBoneTermOnlyWhenItIsWeighted)
{
    const auto dir = test::tempDir ("cli-bone-log");
    test::writeTinyDataset (dir + "/data", 3, 1, 1, 6);
    ASSERT_EQ (runIctus (trainContrastive (dir + "/data", dir + "/m2snet.ictus")).exitCode, 0);
    const auto boneTerms = [&] (const std::string& name, const std::string& weight)
    {
        const auto run =
            runIctus ("train-diffusion --data " + dir + "/data --music-encoder " + dir + "/m2snet.ictus --out " + dir
                      + "/" + name + ".ictus --steps 2 --w-feat 0" + weight + tinyDenoiser);
        EXPECT_EQ (run.exitCode, 0) << run.err;
        std::ifstream log (dir + "/" + name + ".ictus.log.jsonl");
        std::vector<double> terms;
        for (std::string line; std::getline (log, line);)
            if (const auto record = nlohmann::json::parse (line); record.contains ("bone"))
                terms.push_back (record["bone"].get<double>());
        return terms;
    };
    const auto weighted = boneTerms ("weighted", " --w-bone 1");
    ASSERT_FALSE (weighted.empty());
    for (const double term : weighted)
        EXPECT_GT (term, 0.0);                          // an untrained denoiser's limbs are not the data's
    EXPECT_TRUE (boneTerms ("unweighted", "").empty()); // at weight 0 it is not computed, so not logged as 0
    const auto limited = "train-diffusion --data " + dir + "/data --music-encoder " + dir + "/m2snet.ictus --out " + dir
                         + "/limited.ictus --steps 1" + tinyDenoiser;
    expectCleanError (runIctus (limited + " --w-bone-below 0.5"), "limits a bone term that is off: give --w-bone");
    expectCleanError (runIctus (limited + " --w-bone 1 --w-bone-below 0"), "must be above 0");
}

TEST (Cli, ReusesADiffusionModelsMusicEncoderWhenTheFeatureLossIsOff)
{
    const auto dir = test::tempDir ("cli-reuse-encoder");
    const auto common = trainFirstDiffusion (dir);
    ASSERT_FALSE (common.empty());
    expectCleanError (runIctus ("train-diffusion" + common + " --music-encoder " + dir + "/first.ictus --out " + dir
                                + "/x.ictus --w-feat 0.5"),
                      "no motion encoder");
    EXPECT_FALSE (std::filesystem::exists (dir + "/x.ictus"));
    const auto second = runIctus ("train-diffusion" + common + " --music-encoder " + dir + "/first.ictus --out " + dir
                                  + "/second.ictus --w-feat 0");
    ASSERT_EQ (second.exitCode, 0) << second.err;
    expectSameTensors (dir + "/first.ictus", dir + "/second.ictus", "music_encoder.");
}

TEST (Cli, StartsAContextModelFromAnotherModelsWeightsAndGeneratesWithIt)
{
    const auto dir = test::tempDir ("cli-context");
    const auto common = trainFirstDiffusion (dir);
    ASSERT_FALSE (common.empty());
    const auto fromFirst =
        common + " --music-encoder " + dir + "/first.ictus --w-feat 0 --init " + dir + "/first.ictus";
    // a learning rate too small to move a float32 weight: what the run saves is what it started from
    const auto trained =
        runIctus ("train-diffusion" + fromFirst + " --context-frames 8 --lr 1e-30 --out " + dir + "/ctx.ictus");
    ASSERT_EQ (trained.exitCode, 0) << trained.err;
    const auto first = loadCheckpoint (dir + "/first.ictus"), context = loadCheckpoint (dir + "/ctx.ictus");
    EXPECT_EQ (context.config["denoiser"]["context_frames"], 8);
    for (const auto& [name, value] : first.tensors)
        if (name.rfind ("denoiser.", 0) == 0)
        {
            EXPECT_TRUE (torch::allclose (value, context.tensor (name), 0.0, 1e-12)) << name;
        }
    EXPECT_LT (context.tensor ("denoiser.context_embed.weight").abs().max().item<float>(), 1e-20f) << "starts at zero";
    test::writeClickWav (dir + "/clicks.wav", 8.0, 120.0);
    const auto gen = runIctus ("generate --audio " + dir + "/clicks.wav --model " + dir + "/ctx.ictus --out " + dir
                               + "/g --steps 2 --threads 1");
    ASSERT_EQ (gen.exitCode, 0) << gen.err;
    EXPECT_EQ (readNpyTensor (dir + "/g/clicks.npy").size (0), 240);
    expectCleanError (runIctus ("train-diffusion" + fromFirst + " --bar-phase --out " + dir + "/x.ictus"),
                      "condition differs");
    expectCleanError (runIctus ("train-diffusion" + common + " --music-encoder " + dir
                                + "/first.ictus --w-feat 0 --init " + dir + "/ctx.ictus --out " + dir + "/x.ictus"),
                      "context_embed");
    expectCleanError (runIctus ("train-diffusion" + common + " --music-encoder " + dir
                                + "/first.ictus --w-feat 0 --init " + dir + "/m2snet.ictus --out " + dir + "/x.ictus"),
                      "m2snet");
    EXPECT_FALSE (std::filesystem::exists (dir + "/x.ictus"));
}

TEST (Cli, TrainsABeatPhaseModelThatGenerateAndInfoRecognise)
{
    const auto dir = test::tempDir ("cli-beat-phase");
    test::writeTinyDataset (dir + "/data", 3, 1, 1, 6);
    ASSERT_EQ (runIctus (trainContrastive (dir + "/data", dir + "/m2snet.ictus")).exitCode, 0);
    const auto trained =
        runIctus ("train-diffusion --data " + dir + "/data --music-encoder " + dir + "/m2snet.ictus --out " + dir
                  + "/bp.ictus --steps 2 --beat-phase --guidance-dropout 0" + tinyDenoiser);
    ASSERT_EQ (trained.exitCode, 0) << trained.err;
    const auto info = runIctus ("info " + dir + "/bp.ictus");
    EXPECT_NE (info.out.find ("\"beat_phase\": true"), std::string::npos) << info.out;
    EXPECT_NE (info.out.find ("\"music_feats\": 67"), std::string::npos) << info.out;
    test::writeClickWav (dir + "/clicks.wav", 3.0, 120.0);
    const auto gen = runIctus ("generate --audio " + dir + "/clicks.wav --model " + dir + "/bp.ictus --out " + dir
                               + "/g --steps 2 --threads 1");
    ASSERT_EQ (gen.exitCode, 0) << gen.err;
    EXPECT_EQ (readNpyTensor (dir + "/g/clicks.npy").size (0), 90);
    EXPECT_NE (gen.out.find ("guidance 1,"), std::string::npos) << "trained without condition dropout: unguided\n"
                                                                << gen.out;
    test::writeClickWav (dir + "/clicks8.wav", 8.0, 120.0);
    const auto report = runIctus ("generate --audio " + dir + "/clicks8.wav --model " + dir + "/bp.ictus --out " + dir
                                  + "/r --steps 2 --threads 1 --report");
    ASSERT_EQ (report.exitCode, 0) << report.err;
    EXPECT_NE (report.out.find ("beats the model followed"), std::string::npos) << report.out;
    std::ifstream svg (dir + "/r/clicks8.beats.svg");
    EXPECT_NE (std::string (std::istreambuf_iterator<char> (svg), {}).find ("beats followed"), std::string::npos)
        << "the timeline's row of followed beats";
    const auto followed = readBeatFile (dir + "/r/clicks8.beats.txt");
    EXPECT_GT (followed.seconds.size(), 8u) << "--report writes the followed beats as a list --beats reads";
    {
        std::ofstream slower (dir + "/slower.txt");
        for (int b = 0; b < 12; ++b)
            slower << 0.25 + b * (60.0 / 90.0) << "\n";
    }
    const auto given = runIctus ("generate --audio " + dir + "/clicks8.wav --model " + dir + "/bp.ictus --out " + dir
                                 + "/s --steps 2 --threads 1 --report --beats " + dir + "/slower.txt"
                                 + " --mp4 --width 160 --height 120");
    ASSERT_EQ (given.exitCode, 0) << given.err;
    EXPECT_NE (given.out.find ("following 12 beats"), std::string::npos) << given.out;
    EXPECT_NE (given.out.find ("flashing on the 12 beats the model followed"), std::string::npos)
        << "the video flashes on the beats conducted\n"
        << given.out;
    EXPECT_NE (given.out.find ("to the 12 beats the model followed"), std::string::npos) << given.out;
    EXPECT_FALSE (readNpyTensor (dir + "/s/clicks8.npy").equal (readNpyTensor (dir + "/r/clicks8.npy")))
        << "the given beats steer the motion";
    EXPECT_EQ (readBeatFile (dir + "/s/clicks8.beats.txt").seconds.size(), 12u);
    const auto late = runIctus ("generate --audio " + dir + "/clicks8.wav --model " + dir + "/bp.ictus --out " + dir
                                + "/l --steps 2 --threads 1 --start 2 --beats " + dir + "/slower.txt");
    ASSERT_EQ (late.exitCode, 0) << late.err;
    EXPECT_NE (late.out.find ("following 10 beats"), std::string::npos)
        << "beats moved to the excerpt, those a second before it kept\n"
        << late.out;
    expectCleanError (runIctus ("generate --audio " + dir + "/clicks8.wav --model " + dir + "/bp.ictus --out " + dir
                                + "/x --beats " + dir + "/data/train/0/mel.npy"),
                      "mel.npy");
    expectCleanError (runIctus ("train-diffusion --data " + dir + "/data --music-encoder " + dir
                                + "/m2snet.ictus --out " + dir + "/bad.ictus --steps 1 --beat-phase-from truth"
                                + tinyDenoiser),
                      "needs --beat-phase");
}

TEST (Cli, TrainsABeatNetworkAndAttachesItToABarPhaseModel)
{
    const auto dir = test::tempDir ("cli-beat-net");
    test::writeTinyDataset (dir + "/data", 3, 1, 1, 6, true);
    const std::string tinyBeats =
        " --window 3 --batch 2 --channels 8 --layers 2 --workers 1 --threads 1 --val-every 2 --val-batches 1";
    const auto beats =
        runIctus ("train-beats --data " + dir + "/data --out " + dir + "/beats.ictus --steps 3" + tinyBeats);
    ASSERT_EQ (beats.exitCode, 0) << beats.err;
    EXPECT_NE (beats.out.find ("val_beat_on_beats"), std::string::npos) << beats.out;
    ASSERT_EQ (runIctus (trainContrastive (dir + "/data", dir + "/m2snet.ictus")).exitCode, 0);
    const auto trained =
        runIctus ("train-diffusion --data " + dir + "/data --music-encoder " + dir + "/m2snet.ictus --out " + dir
                  + "/bar.ictus --steps 2 --bar-phase --beat-phase-from truth" + tinyDenoiser);
    ASSERT_EQ (trained.exitCode, 0) << trained.err;
    const auto attached = runIctus ("attach-beats --model " + dir + "/bar.ictus --beats " + dir + "/beats.ictus --out "
                                    + dir + "/with.ictus");
    ASSERT_EQ (attached.exitCode, 0) << attached.err;
    const auto info = runIctus ("info " + dir + "/with.ictus");
    EXPECT_NE (info.out.find ("\"bar_phase\": true"), std::string::npos) << info.out;
    EXPECT_NE (info.out.find ("\"music_feats\": 73"), std::string::npos) << info.out;
    EXPECT_NE (info.out.find ("\"channels\": 8"), std::string::npos) << "the beat network's config\n" << info.out;
    EXPECT_NE (info.out.find ("\"total_steps\": 3"), std::string::npos) << "and how it was trained\n" << info.out;
    test::writeClickWav (dir + "/clicks.wav", 3.0, 120.0);
    const auto gen = runIctus ("generate --audio " + dir + "/clicks.wav --model " + dir + "/with.ictus --out " + dir
                               + "/g --steps 2 --threads 1");
    ASSERT_EQ (gen.exitCode, 0) << gen.err;
    EXPECT_EQ (readNpyTensor (dir + "/g/clicks.npy").size (0), 90);
    const auto moved = runIctus ("attach-beats --model " + dir + "/bar.ictus --beats " + dir + "/with.ictus --out "
                                 + dir + "/moved.ictus");
    ASSERT_EQ (moved.exitCode, 0) << "a model's beat network can be taken from it\n" << moved.err;
    ASSERT_EQ (runIctus ("generate --audio " + dir + "/clicks.wav --model " + dir + "/moved.ictus --out " + dir
                         + "/m --steps 2 --threads 1")
                   .exitCode,
               0);
    EXPECT_TRUE (readNpyTensor (dir + "/m/clicks.npy").equal (readNpyTensor (dir + "/g/clicks.npy")))
        << "the same network finds the same beats";
    EXPECT_NE (runIctus ("info " + dir + "/moved.ictus").out.find ("\"total_steps\": 3"), std::string::npos)
        << "its training record goes with it";
    // the decoder's tempo prior goes with the network: around 200 BPM it finds more beats than around 40
    std::map<std::string, std::size_t> found;
    for (const std::string bpm : { "40", "200" })
    {
        const auto prior = runIctus ("attach-beats --model " + dir + "/bar.ictus --beats " + dir + "/beats.ictus --out "
                                     + dir + "/prior" + bpm + ".ictus --preferred-bpm " + bpm);
        ASSERT_EQ (prior.exitCode, 0) << prior.err;
        EXPECT_NE (prior.out.find ("decoded around " + bpm + " BPM"), std::string::npos) << prior.out;
        EXPECT_NE (runIctus ("info " + dir + "/prior" + bpm + ".ictus").out.find ("\"decoder_preferred_bpm\": " + bpm),
                   std::string::npos);
        ASSERT_EQ (runIctus ("beats --audio " + dir + "/clicks.wav --model " + dir + "/prior" + bpm + ".ictus --out "
                             + dir + "/b" + bpm)
                       .exitCode,
                   0);
        std::ifstream list (dir + "/b" + bpm + "/clicks.beats.txt");
        std::string line;
        while (std::getline (list, line))
            found[bpm] += line.empty() || line[0] == '#' ? 0 : 1;
    }
    EXPECT_GT (found["200"], found["40"]) << found["40"] << " beats around 40 BPM, " << found["200"] << " around 200";
    expectCleanError (runIctus ("attach-beats --model " + dir + "/bar.ictus --beats " + dir + "/beats.ictus --out "
                                + dir + "/x.ictus --preferred-bpm 10"),
                      "--preferred-bpm");
    ASSERT_EQ (runIctus ("train-diffusion --data " + dir + "/data --music-encoder " + dir + "/m2snet.ictus --out " + dir
                         + "/plain.ictus --steps 1" + tinyDenoiser)
                   .exitCode,
               0);
    expectCleanError (runIctus ("attach-beats --model " + dir + "/plain.ictus --beats " + dir + "/beats.ictus --out "
                                + dir + "/x.ictus"),
                      "beat phase");
    {
        std::ofstream beatList (dir + "/beats.txt");
        beatList << "0.5 1\n1.0 2\n1.5 1\n";
    }
    expectCleanError (runIctus ("generate --audio " + dir + "/clicks.wav --model " + dir + "/plain.ictus --out " + dir
                                + "/x --beats " + dir + "/beats.txt"),
                      "does not follow beats");
    expectCleanError (
        runIctus ("beats --audio " + dir + "/clicks.wav --model " + dir + "/plain.ictus --out " + dir + "/x"),
        "does not find beats");
    expectCleanError (runIctus ("attach-beats --model " + dir + "/bar.ictus --beats " + dir + "/m2snet.ictus --out "
                                + dir + "/x.ictus"),
                      "beatnet");
    expectCleanError (
        runIctus ("attach-beats --model " + dir + "/bar.ictus --beats " + dir + "/bar.ictus --out " + dir + "/x.ictus"),
        "holds no beat network");
    test::writeTinyDataset (dir + "/untrue", 2, 1, 1, 6);
    expectCleanError (
        runIctus ("train-beats --data " + dir + "/untrue --out " + dir + "/x.ictus --steps 1" + tinyBeats),
        "no true beats");
    EXPECT_FALSE (std::filesystem::exists (dir + "/x.ictus")) << "refusals leave nothing behind";
}

TEST (Cli, BeatsWritesARecordingsBeatsAsABeatListLabelsATempoMapAndAPage)
{
    const auto dir = test::tempDir ("cli-beats");
    test::writeClickWav (dir + "/clicks.wav", 12.0, 120.0);
    const auto r =
        runIctus ("beats --audio " + dir + "/clicks.wav --out " + dir + "/b --report --threads 1"); // the bundled model
    ASSERT_EQ (r.exitCode, 0) << r.err;
    EXPECT_NE (r.out.find ("median tempo"), std::string::npos) << r.out;
    const auto grid = readBeatFile (dir + "/b/clicks.beats.txt");
    ASSERT_GE (grid.seconds.size(), 6u);
    const double period = (grid.seconds.back() - grid.seconds.front()) / double (grid.seconds.size() - 1);
    EXPECT_TRUE (std::abs (period - 0.5) < 0.03 || std::abs (period - 1.0) < 0.05)
        << "clicks at 120 BPM, beats " << period << " s apart";
    EXPECT_EQ (readBeatFile (dir + "/b/clicks.labels.txt").seconds.size(), grid.seconds.size())
        << "the Audacity labels hold the same beats";
    std::ifstream midi (dir + "/b/clicks.tempo.mid", std::ios::binary);
    char magic[4] = {};
    midi.read (magic, 4);
    EXPECT_EQ (std::string (magic, 4), "MThd");
    EXPECT_TRUE (std::filesystem::exists (dir + "/b/clicks.beats.html"));
    expectCleanError (runIctus ("beats --audio " + dir + "/clicks.wav --out " + dir + "/c --start 30"),
                      "the audio ends before --start 30 s");
    {
        std::ofstream silence (dir + "/silence.wav", std::ios::binary); // 8 s of 16-bit zeros at 22.05 kHz
        const auto put = [&] (std::uint32_t v, int bytes)
        { silence.write (reinterpret_cast<const char*> (&v), bytes); };
        const std::uint32_t data = 8 * 22050 * 2;
        silence.write ("RIFF", 4), put (36 + data, 4), silence.write ("WAVEfmt ", 8), put (16, 4), put (1, 2),
            put (1, 2);
        put (22050, 4), put (44100, 4), put (2, 2), put (16, 2), silence.write ("data", 4), put (data, 4);
        silence << std::string (data, '\0');
    }
    expectCleanError (runIctus ("beats --audio " + dir + "/silence.wav --out " + dir + "/s"),
                      "no beats to find: the audio is silent");
    EXPECT_FALSE (fs::exists (dir + "/s"));
}

TEST (Cli, ImportsTheAuthorsCheckpoints)
{
    ICTUS_REQUIRE_REFERENCE();
    const auto dir = test::tempDir ("cli-import");
    for (auto [file, kind] : { std::pair { "public-weights/M2SNet_test_official_pretrained.pt", "m2snet" },
                               std::pair { "public-weights/M2SGAN_official_pretrained.pt", "m2sgan" },
                               std::pair { "golden/dc_denoiser_2layer_T300.tar", "diffusion-conductor" } })
    {
        const auto out = dir + "/" + kind + ".ictus";
        const auto r = runIctus ("import " + test::referencePath (file) + " --out " + out);
        ASSERT_EQ (r.exitCode, 0) << r.err;
        EXPECT_EQ (loadCheckpoint (out).kind, kind);
    }
}
