#include <bccvol/eval/plan_frames.h>
#include <bccvol/lattice/value_range.h>
#include <bccvol/util/error.h>
#include <bccvol/util/progress.h>

namespace bcc {

Scene plan_frame_scene(const Volume& v, int width, int height) {
    Scene s;
    s.width = width;
    s.height = height;
    s.camera = default_camera(v.spec.box);
    const ValueRange range = value_range(v).with_pad;
    s.iso = 0.5 * (range.lo + range.hi);
    return s;
}

PlanFrames time_plan_frames(const PlanSource& src, const PlanResult& p, const PlanOptions& opt, FrameTimer& timer,
                            const PlanFrameOptions& fo) {
    if (fo.frames < 1) throw UsageError("frames: expected at least 1, given " + std::to_string(fo.frames));
    PlanFrames out;
    out.rows.resize(p.rows.size());
    out.renderer = timer.renderer();
    std::uint64_t total = 0, done = 0;
    for (const PlanRow& r : p.rows) total += r.reached && !r.untouched;
    for (std::size_t i = 0; i < p.rows.size(); ++i) {
        const PlanRow& r = p.rows[i];
        if (!r.reached || r.untouched) continue;
        check_cancelled(fo.progress);  // between frames: a frame reports no progress of its own
        if (fo.progress) fo.progress->update(done++, total, candidate_label(r));
        const Volume v = candidate_volume(src, r, opt);
        const Scene s = plan_frame_scene(v, fo.width, fo.height);
        PlanFrame& f = out.rows[i];
        f.timed = true;
        f.ms = 1e300;
        for (Fetch fetch : {Fetch::NN, Fetch::LIN}) {
            // The variants the registry row has (Table 1's n.a. is fetch_lin 0).
            if (fetch == Fetch::LIN && r.kernel->fetch_lin == 0) continue;
            const double ms = timer.frame_ms(v, *r.kernel, fetch, s, fo.frames);
            if (ms < f.ms) {
                f.ms = ms;
                f.fetch = fetch;
            }
        }
        if (out.fastest < 0 || f.ms < out.rows[out.fastest].ms) out.fastest = int(i);
    }
    return out;
}

}  // namespace bcc
