#pragma once
// plan's rendered frame per candidate (docs/DESIGN.md §plan): for every candidate that reaches
// the target and is not the source's own grid (PlanRow::untouched), bccvol render's default
// view of its volume (plan_frame_scene), timed by a FrameTimer the caller passes in (GL:
// lib/gl/frame_timer_gl.h) with each fetch variant the kernel's registry row has, the faster
// kept; then the fastest frame of all.
#include <bccvol/eval/frame_timer.h>
#include <bccvol/eval/plan.h>
#include <bccvol/util/progress.h>

#include <string>
#include <vector>

namespace bcc {

struct PlanFrameOptions {
    int width = 256, height = 256;  // the timed image
    int frames = 3;                 // the median of this many, each variant
    // Told before each candidate's frame: candidates timed of those to time, and its
    // candidate_label. nullptr: nothing is reported.
    ProgressSink* progress = nullptr;
};

struct PlanFrame {
    bool timed = false;  // reached and not untouched: only such a row has a frame
    double ms = 0;       // per frame, the faster variant
    Fetch fetch = Fetch::NN;
};

struct PlanFrames {
    std::vector<PlanFrame> rows;  // one per PlanResult::rows, in its order
    int fastest = -1;             // index of the fastest timed row, -1 when none is timed
    std::string renderer;         // FrameTimer::renderer()
};

// The scene a candidate's frame is timed in: render's default camera for the volume's box
// (default_camera), iso at the middle of its stored values' range (value_range, as render's
// default iso), the Scene's other defaults (empty-space skipping on, as users render).
Scene plan_frame_scene(const Volume& v, int width, int height);

// Each timed row's volume is candidate_volume(src, row, opt), made again: plan keeps only
// the numbers. Ties go to NN, then to the earlier row.
PlanFrames time_plan_frames(const PlanSource& src, const PlanResult& p, const PlanOptions& opt, FrameTimer& timer,
                            const PlanFrameOptions& fo = PlanFrameOptions{});

}  // namespace bcc
