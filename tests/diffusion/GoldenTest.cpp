// Exactness against the reference code's outputs (../shared/reference/golden, see its README): the imported
// 2-layer denoiser's x0 predictions at t = 0, 500, 999 and the 1000-step DDIM sample.
#include "ictus/Error.h"
#include "core/NpyTensor.h"
#include "diffusion/DiffusionModel.h"
#include "diffusion/Sampler.h"
#include "models/TorchArchive.h"
#include "TestSupport.h"

#include <gtest/gtest.h>

#include <cstdio>

using namespace ictus;

namespace
{
std::string golden (const std::string& name)
{
    return test::referencePath ("golden/" + name);
}

/** max |a - b| / max |b|, printed with the absolute figure. */
double relativeError (const torch::Tensor& a, const torch::Tensor& b, const std::string& what)
{
    const double absErr = (a - b).abs().max().item<double>();
    const double scale = b.abs().max().item<double>();
    std::printf ("[golden] %s: max abs diff %.3g, max |ref| %.3g, relative %.3g\n", what.c_str(), absErr, scale,
                 absErr / scale);
    return absErr / scale;
}

struct Golden
{
    DiffusionModel model;
    MusicCondition cond;
};

Golden& goldenModel()
{
    static Golden* g = []
    {
        auto* r = new Golden { importReferenceDiffusion (golden ("dc_denoiser_2layer_T300.tar")), {} };
        torch::NoGradGuard noGrad;
        auto mel = readNpyTensor (golden ("mel.npy")).unsqueeze (0);
        r->cond = r->model->denoiser->encode (r->model->musicFeatures (mel));
        return r;
    }();
    return *g;
}
} // namespace

TEST (Golden, ImportedConfigMatchesTheMetaFile)
{
    ICTUS_REQUIRE_REFERENCE();
    const auto& c = goldenModel().model->config;
    EXPECT_EQ (c.denoiser.layers, 2);
    EXPECT_EQ (c.denoiser.numFrames, 300);
    EXPECT_EQ (c.denoiser.latent, 128);
    EXPECT_EQ (c.denoiser.ffn, 64);
    EXPECT_EQ (c.maxWindow(), 300);
}

TEST (Golden, DenoiserReproducesReferenceX0PredictionsAtT0T500T999)
{
    ICTUS_REQUIRE_REFERENCE();
    auto& g = goldenModel();
    torch::NoGradGuard noGrad;
    for (int t : { 0, 500, 999 })
    {
        auto xt = readNpyTensor (golden ("denoiser_xt_t" + std::to_string (t) + ".npy")).unsqueeze (0);
        auto ref = readNpyTensor (golden ("denoiser_x0hat_t" + std::to_string (t) + ".npy"));
        auto x0 = g.model->denoiser->forward (xt, torch::tensor ({ int64_t (t) }), g.cond)[0];
        EXPECT_LT (relativeError (x0, ref, "x0hat t=" + std::to_string (t)), 1e-4) << "t = " << t;
    }
}

TEST (Golden, QSampleReproducesTheReferenceNoisedInputs)
{
    ICTUS_REQUIRE_REFERENCE();
    auto motion = readNpyTensor (golden ("motion.npy")).reshape ({ 1, 300, 26 });
    auto noise = readNpyTensor (golden ("ddim1000_xT.npy")).unsqueeze (0);
    for (int t : { 0, 500, 999 })
    {
        auto xt = goldenModel().model->diffusion.qSample (motion, torch::tensor ({ int64_t (t) }), noise)[0];
        auto ref = readNpyTensor (golden ("denoiser_xt_t" + std::to_string (t) + ".npy"));
        EXPECT_LT (relativeError (xt, ref, "q_sample t=" + std::to_string (t)), 1e-6) << "t = " << t;
    }
}

TEST (Golden, Ddim1000ReproducesTheReferenceSample)
{
    ICTUS_REQUIRE_REFERENCE();
    auto& g = goldenModel();
    auto xT = readNpyTensor (golden ("ddim1000_xT.npy")).unsqueeze (0);
    SampleOptions o;
    o.steps = 1000;
    auto gen = seededGenerator (0);
    auto x = ddimSample (g.model->denoiser, g.model->diffusion, g.cond, nullptr, xT, o, gen);
    // 1000 float32 steps on a different BLAS: measured 1e-5-ish relative here; stated tolerance 1e-3.
    EXPECT_LT (relativeError (x[0], readNpyTensor (golden ("ddim1000_sample.npy")), "ddim1000 sample"), 1e-3);
}

TEST (Golden, ImportAcceptsModulePrefixedKeys)
{
    ICTUS_REQUIRE_REFERENCE();
    auto archive = readTorchArchive (golden ("dc_denoiser_2layer_T300.tar"));
    auto tensors = archive.tensorsUnder ("encoder.");
    for (auto& [k, v] : tensors)
        k = "module." + k;
    DiffusionModel m (referenceConfigFromTensors (tensors, "prefixed"));
    loadReferenceStateDict (m, tensors, "prefixed");
    auto& g = goldenModel();
    EXPECT_TRUE (torch::equal (m->denoiser->sequence_embedding, g.model->denoiser->sequence_embedding));
    EXPECT_TRUE (torch::equal (m->music_encoder->named_buffers()["conv4.1.running_var"],
                               g.model->music_encoder->named_buffers()["conv4.1.running_var"]));
}

TEST (Golden, ImportRefusesMissingExtraAndMisshapenTensors)
{
    ICTUS_REQUIRE_REFERENCE();
    auto tensors = readTorchArchive (golden ("dc_denoiser_2layer_T300.tar")).tensorsUnder ("encoder.");
    DiffusionModel m (referenceConfigFromTensors (tensors, "x"));
    auto missing = tensors;
    missing.pop_back();
    EXPECT_THROW (loadReferenceStateDict (m, missing, "missing"), Error);
    auto extra = tensors;
    extra.push_back ({ "bogus.weight", torch::zeros ({ 2 }) });
    EXPECT_THROW (loadReferenceStateDict (m, extra, "extra"), Error);
    auto bad = tensors;
    bad.front().second = torch::zeros ({ 3, 3 });
    EXPECT_THROW (loadReferenceStateDict (m, bad, "bad"), Error);
    EXPECT_THROW (importReferenceDiffusion (golden ("mel.npy")), Error);
}
