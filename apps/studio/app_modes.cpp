// The two modes behind one face, the crashed run's sessions, and both modes' autosaves.
#include <cstdio>

#include "app.hpp"
#include "session/param_set.hpp"

namespace flowsculpt::studio {

Modes::Modes(Startup& start)
    : shape(std::move(start.shape_file), start.shape_path),
      sketch(std::move(start.sketch_file), start.preset_dirs),
      shape_path(start.shape_path) {
  if (!start.user_preset_dir.empty()) sketch.set_user_preset_dir(start.user_preset_dir);
  if (auto st = shape.init_gl(); !st) gl_failed = true, fail(st.error().message);
  if (auto st = sketch.init_gl(); !st) gl_failed = true, fail(st.error().message);
  sketch_mode = start.first_mode == "sketch";
  // Which mode each crashed session belongs to (by its scene); one for another scene is left.
  for (session::Session& p : start.pending) {
    const SessionOf of = owner(p);
    if (of == SessionOf::kOtherScene) {
      std::fprintf(stderr, "flowsculpt-studio: autosave not restored: it is for the scene %s\n", p.scene_path.c_str());
      continue;
    }
    pending.push_back(std::move(p));
    pending_sketch.push_back(of == SessionOf::kSketch);
  }
  if (!pending.empty() && start.options.restore) restore_pending();
  if (!start.script.empty()) sketch_mode ? sketch.play(std::move(start.script)) : shape.play(std::move(start.script));
  if (auto sets = session::parse_param_sets(start.options.sets))  // checked in main()
    for (const session::ParamSet& p : sets.value())
      p.engine == session::Engine::kSketch ? sketch.send_external(p.command) : shape.send_external(p.command);
  prompt = !pending.empty();
  activate();
}

SessionOf Modes::owner(const session::Session& s) const {
  if (s.scene_path == sketch.scene_path()) return SessionOf::kSketch;
  return s.scene_path == shape_path ? SessionOf::kShape : SessionOf::kOtherScene;
}

void Modes::activate() {
  shape.set_active(!sketch_mode);
  sketch.set_active(sketch_mode);
}

void Modes::switch_mode() {
  end_gesture();  // nothing stays half drawn
  sketch_mode = !sketch_mode;
  activate();
}

void Modes::restore_pending() {
  for (std::size_t k = 0; k < pending.size(); ++k) {
    if (pending_sketch[k]) sketch.restore(std::move(pending[k]));
    else shape.restore(std::move(pending[k]));
  }
  if (!pending.empty()) sketch_mode = pending_sketch.front();
  pending.clear();
}

Autosave::Autosave(io::Autosaver shape_saver, io::Autosaver sketch_saver)
    : shape(std::move(shape_saver)), sketch(std::move(sketch_saver)) {
  if (auto st = shape.start(wall()); !st) {
    std::fprintf(stderr, "flowsculpt-studio: no autosave: %s\n", st.error().message.c_str());
  } else if (auto st2 = sketch.start(wall()); !st2) {
    std::fprintf(stderr, "flowsculpt-studio: no autosave: %s\n", st2.error().message.c_str());
    shape.finish();
  } else {
    on = true;
  }
}

void Autosave::save_due(const Modes& modes) {
  auto save = [](io::Autosaver& a, auto latest_and_revision) {
    const auto [latest, revision] = latest_and_revision;
    if (!latest) return;
    auto saved = a.maybe_save(wall(), revision, [&] { return *latest; });
    if (!saved) std::fprintf(stderr, "flowsculpt-studio: autosave: %s\n", saved.error().message.c_str());
  };
  save(shape, modes.shape.latest_session());
  save(sketch, modes.sketch.latest_session());
}

void Autosave::finish() {
  if (on) shape.finish(), sketch.finish();
}

}  // namespace flowsculpt::studio
