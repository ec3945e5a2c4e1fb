// analogy_render's sequences (--frames with --orbit, --camera-path or --mesh-sequence): the frame
// source the flags name, ss::sequence::render_sequence over it, each frame written to the --out
// pattern (atomically) while the next one is drawn, the --video MP4 (renamed onto its name once every frame is
// in), the progress bar on a terminal, the --stats JSON of per-frame timings and the --manifest.
// An interruption (ss::Cancelled) or an error stops at once: the frames written stay whole (a
// write under way finishes), the one being drawn writes nothing, the video and stats are not
// written. --stats: per frame, the drawing thread's render, motion, synthesis and total (with any
// wait for the previous frame's write), and the writer's write.
#pragma once

#include <string>

#include "cli.hpp"
#include "ss/core/atlas.hpp"

namespace ss::apps {

// Renders the sequence `a` asks for (a.sequence.on) with the style already loaded. Throws
// ss::InputError for an unreadable mesh, mesh sequence or camera path (one line naming it),
// ss::Cancelled, and what the renderer, synthesis and writers throw.
void run_sequence(const AnalogyRenderArgs& a, const ss::StyleAtlas& atlas, const std::string& style_how,
                  double style_ms);

}  // namespace ss::apps
