#include "diffusion/Distillation.h"

#include "diffusion/Sampler.h"

#include "ictus/Error.h"

#include <algorithm>

namespace ictus
{

std::vector<int64_t> teacherTimesteps (const std::vector<int64_t>& student)
{
    std::vector<int64_t> out;
    for (std::size_t i = 0; i < student.size(); ++i)
    {
        const int64_t t = student[i], next = i + 1 < student.size() ? student[i + 1] : -1;
        check (next < t, "distillation: the student's timesteps must descend");
        out.push_back (t);
        const int64_t mid = next + (t - next) / 2; // (t + next) / 2 rounded down, also for next = -1
        if (mid > next && mid < t)
            out.push_back (mid);
    }
    return out;
}

std::vector<std::vector<int64_t>> distillationSchedules (const std::vector<int64_t>& last, int rounds)
{
    check (rounds >= 1, "distillation: at least one round");
    std::vector<std::vector<int64_t>> schedules (std::size_t (rounds) + 1);
    schedules.back() = last;
    for (int r = rounds - 1; r >= 0; --r)
        schedules[std::size_t (r)] = teacherTimesteps (schedules[std::size_t (r) + 1]);
    return schedules;
}

namespace
{
/** alpha-bar of each sample's step (1 for -1, the end), float32 shaped (B, 1, 1). */
torch::Tensor alphaBarOf (const GaussianDiffusion& d, const torch::Tensor& t)
{
    std::vector<float> values;
    const auto steps = t.to (torch::kInt64).contiguous();
    for (int64_t i = 0; i < steps.numel(); ++i)
    {
        const int64_t s = steps.data_ptr<int64_t>()[i];
        check (s >= -1 && s < d.steps(), "distillation: step " + std::to_string (s) + " outside the diffusion");
        values.push_back (s < 0 ? 1.0f : float (d.alphaBar (s)));
    }
    return torch::tensor (values).view ({ -1, 1, 1 });
}

/** A teacher's x0 at (x, t), guided when its guidance is not 1, at each sample's step whose t / T lies in the
    teacher's interval and at its always-guided keypoints (the sampler's rule). */
torch::Tensor teacherX0 (const DistillationTeacher& teacher, const GaussianDiffusion& d, const MusicCondition& cond,
                         const MusicCondition* uncond, const torch::Tensor& x, const torch::Tensor& t)
{
    auto& den = *teacher.denoiser;
    auto x0 = d.predictX0 (den->forward (x, t, cond), x, t);
    if (teacher.guidance == 1.0)
        return x0;
    auto x0u = d.predictX0 (den->forward (x, t, *uncond), x, t);
    const auto where = t.to (torch::kFloat64) / double (d.steps());
    const auto scale = guidanceScales (where, teacher.guidance, teacher.guidanceLow, teacher.guidanceHigh,
                                       teacher.alwaysGuided, x0.size (2));
    return x0u + (x0 - x0u) * scale.to (x0.scalar_type());
}
} // namespace

torch::Tensor ddimStepPerSample (const GaussianDiffusion& d, const torch::Tensor& xt, const torch::Tensor& t,
                                 const torch::Tensor& next, const torch::Tensor& x0)
{
    const auto ab = alphaBarOf (d, t), abNext = alphaBarOf (d, next);
    const auto eps = (xt / ab.sqrt() - x0) / (1.0 / ab - 1.0).sqrt();
    return x0 * abNext.sqrt() + eps * (1.0 - abNext).clamp_min (0.0).sqrt();
}

torch::Tensor x0Reaching (const GaussianDiffusion& d, const torch::Tensor& xt, const torch::Tensor& t,
                          const torch::Tensor& next, const torch::Tensor& target)
{
    const auto ab = alphaBarOf (d, t), abNext = alphaBarOf (d, next);
    const auto ratio = (1.0 - abNext).clamp_min (0.0).sqrt() / (1.0 - ab).sqrt(); // sigma_next / sigma_t
    return (target - ratio * xt) / (abNext.sqrt() - ratio * ab.sqrt());
}

DiffusionModel splitStylizationCopy (const DiffusionModel& perFrame)
{
    check (! perFrame->config.denoiser.splitStylization, "distillation: the model's stylization is already split");
    auto config = perFrame->config;
    config.denoiser.splitStylization = true;
    DiffusionModel copy (config);
    torch::NoGradGuard noGrad;
    auto to = copy->named_parameters (true);
    auto toBuffers = copy->named_buffers (true);
    for (const auto& item : perFrame->named_parameters (true))
        to[item.key()].copy_ (item.value());
    for (const auto& item : perFrame->named_buffers (true))
        toBuffers[item.key()].copy_ (item.value());
    for (auto& layer : copy->denoiser->layers)
        for (auto* block :
             { layer->sa_block->proj_out.get(), layer->ca_block->proj_out.get(), layer->ffn->proj_out.get() })
        {
            block->musicLinear->weight.copy_ (block->embLinear->weight);
            block->musicLinear->bias.zero_();
        }
    copy->train (perFrame->is_training());
    return copy;
}

DistillationTerms distillationStep (Denoiser& student, const GaussianDiffusion& d, const torch::Tensor& x0,
                                    const torch::Tensor& features, const std::vector<int64_t>& studentTimesteps,
                                    const DistillationTeacher& teacher, SampleDraws& draws)
{
    check (x0.dim() == 3 && features.dim() == 3 && x0.size (0) == features.size (0) && x0.size (1) == features.size (1),
           "distillation: motion " + c10::str (x0.sizes()) + " and condition " + c10::str (features.sizes())
               + " must be (B, T, 26) and (B, T, F)");
    check (teacher.denoiser != nullptr && ! studentTimesteps.empty(), "distillation: a teacher and a schedule");
    const auto B = x0.size (0);
    const auto& S = studentTimesteps;
    const auto& teacherSteps = teacher.timesteps;
    const auto index = draws.randint (0, int64_t (S.size()));
    const auto rows = static_cast<std::size_t> (B);
    std::vector<int64_t> t (rows), mid (rows), next (rows);
    std::vector<float> hasMid (rows);
    double indexSum = 0.0;
    for (std::size_t b = 0; b < rows; ++b)
    {
        const auto i = static_cast<std::size_t> (index[int64_t (b)].item<int64_t>());
        indexSum += double (i);
        t[b] = S[i];
        next[b] = i + 1 < S.size() ? S[i + 1] : -1;
        const auto at = std::find (teacherSteps.begin(), teacherSteps.end(), t[b]);
        check (at != teacherSteps.end(),
               "distillation: the teacher's schedule lacks the student's step " + std::to_string (t[b]));
        const int64_t after = at + 1 != teacherSteps.end() ? *(at + 1) : -1;
        check (after >= next[b],
               "distillation: the teacher's schedule skips the student's step " + std::to_string (next[b]));
        hasMid[b] = after > next[b] ? 1.0f : 0.0f;
        mid[b] = after;
    }
    const auto tt = torch::tensor (t), tMid = torch::tensor (mid), tNext = torch::tensor (next);
    const auto noise = draws.randn ({ x0.size (1), x0.size (2) }).to (x0.options());
    const auto xt = d.qSample (x0, tt, noise);
    torch::Tensor target;
    {
        torch::NoGradGuard noGrad;
        auto& den = *teacher.denoiser;
        const auto cond = den->encode (features);
        const auto uncond = teacher.guidance != 1.0 ? den->unconditional (B) : MusicCondition();
        const auto* u = teacher.guidance != 1.0 ? &uncond : nullptr;
        auto xMid = ddimStepPerSample (d, xt, tt, tMid, teacherX0 (teacher, d, cond, u, xt, tt));
        if (std::find (hasMid.begin(), hasMid.end(), 1.0f) == hasMid.end())
            target = x0Reaching (d, xt, tt, tNext, xMid); // every sample's step taken once (a same-steps teacher)
        else
        {
            const auto second = tMid.clamp_min (0); // a sample without a midpoint is already at its next step
            auto xNext = ddimStepPerSample (d, xMid, second, tNext, teacherX0 (teacher, d, cond, u, xMid, second));
            const auto twice = torch::tensor (hasMid).view ({ -1, 1, 1 });
            target = x0Reaching (d, xt, tt, tNext, twice * xNext + (1.0 - twice) * xMid);
        }
    }
    const auto pred = d.predictX0 (student->forward (xt, tt, student->encode (features)), xt, tt);
    const auto ab = alphaBarOf (d, tt).view ({ -1 });
    const auto weight = (ab / (1.0 - ab)).clamp_min (1.0);
    const auto perSample = (pred - target).pow (2).mean ({ 1, 2 });
    DistillationTerms terms;
    terms.total = (weight * perSample).mean();
    terms.mse = perSample.mean().detach();
    terms.meanStep = indexSum / double (B);
    return terms;
}

} // namespace ictus
