// FGD (Frechet distance of Gaussians) under the paper protocol (B6) and the corrected one, float64 BLAS + eigh.
#include "metrics/Metrics.h"

#include "ictus/Error.h"

#include <cmath>
#include <limits>
#include <string>

// The BLAS symmetric rank-k update (libblas.so.3: OpenBLAS through Debian's alternatives; libtorch links it too).
extern "C" void dsyrk_ (const char* uplo, const char* trans, const int* n, const int* k, const double* alpha,
                        const double* a, const int* lda, const double* beta, double* c, const int* ldc, std::size_t,
                        std::size_t);

namespace ictus
{
namespace
{

/** X^T X of a contiguous row-major (N, D) float64 matrix with one dsyrk (half the flops of a gemm). */
torch::Tensor gram (const torch::Tensor& x)
{
    const int n = int (x.size (1)), k = int (x.size (0));
    auto c = torch::zeros ({ n, n }, torch::kFloat64);
    const double alpha = 1.0, beta = 0.0;
    // Row-major (k, n) is column-major (n, k): C = A A^T, upper triangle in column-major = lower in row-major.
    dsyrk_ ("U", "N", &n, &k, &alpha, x.data_ptr<double>(), &n, &beta, c.data_ptr<double>(), &n, 1, 1);
    const auto lower = torch::tril (c);
    return lower + torch::tril (c, -1).t();
}

constexpr double imaginaryTolerance = 1e-3; // np.allclose(diag(covmean).imag, 0, atol=1e-3)
constexpr double fallbackDistance = 1e10;

/** The symmetric PSD square root V diag(sqrt(max(e, 0))) V^T. */
torch::Tensor symmetricSqrt (const torch::Tensor& s)
{
    const auto [values, vectors] = torch::linalg::eigh (s, "L");
    return torch::mm (vectors * values.clamp_min (0.0).sqrt().unsqueeze (0), vectors.t());
}

/** tr sqrtm(S1 S2) = sum sqrt(eig(sqrt(S1) S2 sqrt(S1))); imaginary = largest sqrt(-lambda) of negative ones. */
std::pair<double, double> traceSqrtProduct (const torch::Tensor& s1, const torch::Tensor& s2)
{
    const auto root = symmetricSqrt (s1);
    auto m = torch::mm (torch::mm (root, s2), root);
    m = 0.5 * (m + m.t());
    const auto lambda = torch::linalg::eigvalsh (m, "L");
    const double trace = lambda.clamp_min (0.0).sqrt().sum().item<double>();
    const double imaginary = (-lambda).clamp_min (0.0).sqrt().max().item<double>();
    return { trace, imaginary };
}

/** One attempt; non-finite (or a failed eigendecomposition) reads as NaN. */
std::pair<double, double> tryTraceSqrtProduct (const torch::Tensor& s1, const torch::Tensor& s2)
{
    try
    {
        return traceSqrtProduct (s1, s2);
    }
    catch (const c10::Error&)
    {
        return { std::numeric_limits<double>::quiet_NaN(), 0.0 };
    }
}

/** Checks a Gaussian is a (D) mean with a (D, D) covariance. */
void checkGaussian (const Gaussian& g, int64_t dims, const std::string& which)
{
    check (g.mean.defined() && g.covariance.defined(), "Frechet distance: the " + which + " Gaussian is empty");
    if (g.mean.dim() != 1 || g.covariance.dim() != 2 || g.covariance.size (0) != g.mean.size (0)
        || g.covariance.size (1) != g.mean.size (0) || g.mean.size (0) != dims)
        throw Error ("Frechet distance", "the " + which + " Gaussian has the wrong shape",
                     "mean (" + std::to_string (dims) + ") and covariance (D, D)", std::to_string (g.mean.size (0)));
}

/** Checks a list of channel-first clip features is non-empty, 2-D and of one shape. */
void checkClipFeatures (const ClipTensors& clips, const std::string& metric)
{
    check (! clips.empty(), metric + ": no clips");
    for (std::size_t i = 0; i < clips.size(); ++i)
        if (clips[i].dim() != 2 || clips[i].sizes() != clips.front().sizes())
            throw Error (metric, "clip " + std::to_string (i) + " features must be (C, T) like clip 0",
                         std::to_string (clips.front().dim()) + "-D", std::to_string (clips[i].dim()) + "-D");
}

} // namespace

Gaussian fitGaussian (const torch::Tensor& rows)
{
    check (rows.dim() == 2 && rows.size (0) >= 2, "fitGaussian: needs a (N, D) matrix with N >= 2 rows");
    torch::NoGradGuard noGrad;
    const auto x = rows.to (torch::kFloat64);
    const auto mean = x.mean (0);
    const auto centred = (x - mean.unsqueeze (0)).contiguous();
    const bool fitsInt = centred.size (0) < (int64_t (1) << 31) && centred.size (1) < (int64_t (1) << 31);
    const auto products = fitsInt ? gram (centred) : torch::mm (centred.t(), centred);
    return { mean, products / double (rows.size (0) - 1) };
}

FrechetResult frechetDistance (const Gaussian& first, const Gaussian& second, double eps)
{
    checkGaussian (first, first.mean.size (0), "first");
    checkGaussian (second, first.mean.size (0), "second");
    torch::NoGradGuard noGrad;
    const auto s1 = first.covariance.to (torch::kFloat64), s2 = second.covariance.to (torch::kFloat64);
    FrechetResult result;
    auto [trace, imaginary] = tryTraceSqrtProduct (s1, s2);
    if (! std::isfinite (trace))
    {
        result.retried = true;
        const auto offset = torch::eye (s1.size (0), torch::kFloat64) * eps;
        std::tie (trace, imaginary) = tryTraceSqrtProduct (s1 + offset, s2 + offset);
    }
    result.maxImaginary = imaginary;
    if (imaginary > imaginaryTolerance)
    {
        result.fellBack = true;
        result.distance = fallbackDistance;
        return result;
    }
    const auto diff = first.mean.to (torch::kFloat64) - second.mean.to (torch::kFloat64);
    result.distance =
        diff.dot (diff).item<double>() + s1.trace().item<double>() + s2.trace().item<double>() - 2.0 * trace;
    return result;
}

torch::Tensor stackRows (const ClipTensors& clips)
{
    check (! clips.empty(), "stackRows: no clips");
    ClipTensors rows;
    for (const auto& clip : clips)
        rows.push_back (clip.to (torch::kFloat64).reshape ({ -1, clip.size (clip.dim() - 1) }));
    return torch::cat (rows, 0);
}

FrechetResult fgdPaper (const ClipTensors& realFeatures, const ClipTensors& generatedFeatures)
{
    checkClipFeatures (realFeatures, "FGD (paper)");
    checkClipFeatures (generatedFeatures, "FGD (paper)");
    check (realFeatures.front().size (1) == generatedFeatures.front().size (1),
           "FGD (paper): real and generated clips differ in length T");
    torch::NoGradGuard noGrad;
    const auto generated = fitGaussian (stackRows (generatedFeatures));
    const auto real = fitGaussian (stackRows (realFeatures));
    return frechetDistance (generated, real);
}

torch::Tensor clipSamples (const ClipTensors& features, ClipPooling pooling)
{
    checkClipFeatures (features, "FGD (corrected)");
    torch::NoGradGuard noGrad;
    ClipTensors samples;
    for (const auto& clip : features)
    {
        const auto c = clip.to (torch::kFloat64);
        samples.push_back (pooling == ClipPooling::timeMean ? c.mean (1).unsqueeze (0) : c.t());
    }
    return torch::cat (samples, 0);
}

FrechetResult fgdCorrected (const ClipTensors& realFeatures, const ClipTensors& generatedFeatures, ClipPooling pooling)
{
    const auto real = clipSamples (realFeatures, pooling), generated = clipSamples (generatedFeatures, pooling);
    check (real.size (1) == generated.size (1), "FGD (corrected): real and generated features differ in channels");
    return frechetDistance (fitGaussian (generated), fitGaussian (real));
}

double featureDistancePaper (const ClipTensors& realFeatures, const ClipTensors& generatedFeatures)
{
    checkClipFeatures (realFeatures, "feat_dist");
    checkClipFeatures (generatedFeatures, "feat_dist");
    torch::NoGradGuard noGrad;
    const auto real = stackRows (realFeatures), generated = stackRows (generatedFeatures);
    check (real.sizes() == generated.sizes(), "feat_dist: the real and generated stacks differ in shape");
    return (real - generated).abs().sum (1).mean().item<double>();
}

} // namespace ictus
