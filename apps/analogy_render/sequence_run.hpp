// analogy_render's sequences (--frames with --orbit, --camera-path or --mesh-sequence): the frame
// source the flags name, ss::sequence::render_sequence over it, each frame written to the --out
// pattern as it is drawn (atomically), the --video MP4 (renamed onto its name once every frame is
// in), the progress bar on a terminal, the --stats JSON of per-frame timings and the --manifest.
// An interruption (ss::Cancelled) or an error stops at once: the frames written stay whole, the
// one under way writes nothing, the video and stats are not written.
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
