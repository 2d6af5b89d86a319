#include "tako/debug/DebugUi.h"

#include "tako/aero/KiteAero.h"

#include <imgui.h>
#include <backends/imgui_impl_opengl3.h>
#include <backends/imgui_impl_sdl.h>

#include <SDL2/SDL.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace tako::debug {
namespace {

ImU32 toImColour(const Color& c) {
  return IM_COL32(static_cast<int>(c.r * 255.0f), static_cast<int>(c.g * 255.0f), static_cast<int>(c.b * 255.0f),
                  static_cast<int>(c.a * 255.0f));
}

bool combo(const char* label, int& index, const std::vector<std::string>& items) {
  if (items.empty()) return false;
  index = std::clamp(index, 0, static_cast<int>(items.size()) - 1);
  bool changed = false;
  if (ImGui::BeginCombo(label, items[static_cast<std::size_t>(index)].c_str())) {
    for (int i = 0; i < static_cast<int>(items.size()); ++i) {
      const bool selected = i == index;
      if (ImGui::Selectable(items[static_cast<std::size_t>(i)].c_str(), selected)) {
        changed = i != index;
        index = i;
      }
    }
    ImGui::EndCombo();
  }
  return changed;
}

}  // namespace

void History::add(double value) {
  const auto v = static_cast<float>(value);
  if (m_values.size() < m_capacity) {
    m_values.push_back(v);
  } else {
    m_values[m_next] = v;
    m_next = (m_next + 1) % m_capacity;
  }
}

void History::values(std::vector<float>& out) const {
  out.clear();
  if (m_values.size() < m_capacity) {
    out = m_values;
    return;
  }
  out.insert(out.end(), m_values.begin() + static_cast<std::ptrdiff_t>(m_next), m_values.end());
  out.insert(out.end(), m_values.begin(), m_values.begin() + static_cast<std::ptrdiff_t>(m_next));
}

double History::latest() const {
  if (m_values.empty()) return 0.0;
  if (m_values.size() < m_capacity) return m_values.back();
  return m_values[(m_next + m_capacity - 1) % m_capacity];
}

Result<CoefficientCurves> makeCurves(const aero::KiteDef& def, const aero::CoefficientTables& tables) {
  auto kiteAero = aero::KiteAero::create(def, tables);
  if (!kiteAero) return kiteAero.error();
  CoefficientCurves c;
  // 1° steps from 0° to 90°: the tables' own resolution.
  for (int deg = 0; deg <= 90; ++deg) {
    const aero::Coefficients k = kiteAero->coefficientsAt(degToRad(deg));
    c.alphaDeg.push_back(static_cast<float>(deg));
    c.cl.push_back(static_cast<float>(k.cl));
    c.cd.push_back(static_cast<float>(k.cd));
  }
  return c;
}

namespace {
// Dear ImGui's SDL and OpenGL backends keep one global state: one live DebugUi at a time.
bool gLive = false;
}  // namespace

Result<std::unique_ptr<DebugUi>> DebugUi::create(SDL_Window* window, void* glContext) {
  if (gLive) return makeError("", "imgui", "another DebugUi is live (ImGui's backends allow one per process)");
  std::unique_ptr<DebugUi> ui(new DebugUi());
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  // No imgui.ini next to wherever the game was started.
  io.IniFilename = nullptr;
  ImGui::StyleColorsDark();
  ImGui::GetStyle().WindowRounding = 4.0f;
  ImGui::GetStyle().Alpha = 0.92f;
  if (!ImGui_ImplSDL2_InitForOpenGL(window, glContext)) {
    ImGui::DestroyContext();
    return makeError("", "imgui", "the SDL2 backend did not start");
  }
  if (!ImGui_ImplOpenGL3_Init("#version 330 core")) {
    ImGui_ImplSDL2_Shutdown();
    ImGui::DestroyContext();
    return makeError("", "imgui", "the OpenGL 3 backend did not start (GL 3.3 core needed)");
  }
  ui->m_started = true;
  gLive = true;
  return ui;
}

DebugUi::~DebugUi() {
  if (!m_started) return;
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplSDL2_Shutdown();
  ImGui::DestroyContext();
  gLive = false;
}

bool DebugUi::processEvent(const SDL_Event& event) {
  ImGui_ImplSDL2_ProcessEvent(&event);
  const ImGuiIO& io = ImGui::GetIO();
  const bool mouse = event.type == SDL_MOUSEMOTION || event.type == SDL_MOUSEBUTTONDOWN || event.type == SDL_MOUSEBUTTONUP || event.type == SDL_MOUSEWHEEL;
  const bool keys = event.type == SDL_KEYDOWN || event.type == SDL_KEYUP || event.type == SDL_TEXTINPUT;
  return (mouse && io.WantCaptureMouse) || (keys && io.WantCaptureKeyboard);
}

void DebugUi::beginFrame() {
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplSDL2_NewFrame();
  ImGui::NewFrame();
}

void DebugUi::hud(const HudData& d) {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(ImVec2(vp->WorkPos.x + 10.0f, vp->WorkPos.y + vp->WorkSize.y - 10.0f), ImGuiCond_Always, ImVec2(0.0f, 1.0f));
  ImGui::SetNextWindowBgAlpha(0.55f);
  ImGui::Begin("HUD", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav);
  ImGui::Text("%s   t %.1f s   %s", d.kiteName.c_str(), d.simTimeS, d.device.c_str());
  // The tension gauge: green, amber near the line's working range, red beyond.
  const double frac = std::clamp(d.tensionN / std::max(d.tensionFullScaleN, 1e-6), 0.0, 1.0);
  const ImVec4 colour = frac < 0.6 ? ImVec4(0.3f, 0.75f, 0.3f, 1) : frac < 0.85 ? ImVec4(0.9f, 0.65f, 0.1f, 1) : ImVec4(0.9f, 0.2f, 0.15f, 1);
  ImGui::PushStyleColor(ImGuiCol_PlotHistogram, colour);
  char overlay[48];
  std::snprintf(overlay, sizeof overlay, "tension %.1f N", d.tensionN);
  ImGui::ProgressBar(static_cast<float>(frac), ImVec2(260.0f, 0.0f), overlay);
  ImGui::PopStyleColor();
  ImGui::Text("line out %.1f m   altitude %.1f m", d.lineOutM, d.altitudeM);
  ImGui::Text("wind %.1f m/s toward %.0f deg   beta_F %.1f deg   alpha %.1f deg", d.windSpeedMps, d.windDirectionDeg, d.elevationDeg,
              d.angleOfAttackDeg);
  if (!d.status.empty()) ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.3f, 1.0f), "%s", d.status.c_str());
  ImGui::End();
}

namespace {

ImVec4 toImVec4(const Color& c, float alpha = 1.0f) { return ImVec4(c.r, c.g, c.b, c.a * alpha); }

// The tension gauge's colour: green, amber near the line's working range, red beyond.
ImVec4 gaugeColour(double fraction) {
  return fraction < 0.6 ? ImVec4(0.3f, 0.75f, 0.3f, 1) : fraction < 0.85 ? ImVec4(0.9f, 0.65f, 0.1f, 1) : ImVec4(0.9f, 0.2f, 0.15f, 1);
}

}  // namespace

void DebugUi::matchHud(const MatchHudData& d) {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  const ImGuiWindowFlags fixed = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoFocusOnAppearing |
                                 ImGuiWindowFlags_NoNav | ImGuiWindowFlags_NoInputs;
  // The clock and the event log, top left under the menu's title bar.
  ImGui::SetNextWindowPos(ImVec2(vp->WorkPos.x + 10.0f, vp->WorkPos.y + 40.0f), ImGuiCond_Always);
  ImGui::SetNextWindowBgAlpha(0.55f);
  ImGui::Begin("##match-clock", nullptr, fixed);
  const int left = static_cast<int>(std::ceil(std::max(0.0, d.timeLeftS)));
  ImGui::Text("%s   %d:%02d left", d.matchName.c_str(), left / 60, left % 60);
  for (const std::string& e : d.events) ImGui::TextColored(ImVec4(1.0f, 0.85f, 0.4f, 1.0f), "%s", e.c_str());
  if (!d.status.empty()) ImGui::TextColored(ImVec4(1.0f, 0.6f, 0.3f, 1.0f), "%s", d.status.c_str());
  ImGui::End();
  // One card per flyer, side by side along the bottom, in match order.
  const std::size_t n = d.players.size();
  if (n == 0) return;
  const float gap = 8.0f;
  const float width = std::min(230.0f, (vp->WorkSize.x - gap * static_cast<float>(n + 1)) / static_cast<float>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const MatchPlayerHud& p = d.players[i];
    char id[32];
    std::snprintf(id, sizeof id, "##player%zu", i);
    ImGui::SetNextWindowPos(ImVec2(vp->WorkPos.x + gap + static_cast<float>(i) * (width + gap), vp->WorkPos.y + vp->WorkSize.y - gap),
                            ImGuiCond_Always, ImVec2(0.0f, 1.0f));
    ImGui::SetNextWindowSize(ImVec2(width, 0.0f), ImGuiCond_Always);
    ImGui::SetNextWindowBgAlpha(p.out ? 0.35f : 0.6f);
    ImGui::Begin(id, nullptr, fixed & ~ImGuiWindowFlags_AlwaysAutoResize);
    const float dim = p.out ? 0.55f : 1.0f;
    // A swatch of the kite's colour, then the name in it.
    const ImVec2 at = ImGui::GetCursorScreenPos();
    const float h = ImGui::GetTextLineHeight();
    ImGui::GetWindowDrawList()->AddRectFilled(at, ImVec2(at.x + h, at.y + h), toImColour(p.colour));
    ImGui::Dummy(ImVec2(h, h));
    ImGui::SameLine();
    ImGui::TextColored(toImVec4(p.colour, dim), "%s", p.name.c_str());
    ImGui::SameLine();
    const bool shout = p.status == "CUT" || p.status == "WINNER";
    ImGui::TextColored(shout ? ImVec4(1.0f, 0.9f, 0.3f, 1.0f) : ImVec4(0.85f, 0.85f, 0.85f, dim), "%s%s", p.status.c_str(),
                       p.inContact ? "  (crossed!)" : "");
    ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyle().Colors[ImGuiCol_TextDisabled]);
    ImGui::TextUnformatted(p.pilot.c_str());
    ImGui::PopStyleColor();
    const double frac = std::clamp(p.tensionN / std::max(p.tensionFullScaleN, 1e-6), 0.0, 1.0);
    ImGui::PushStyleColor(ImGuiCol_PlotHistogram, gaugeColour(frac));
    char text[48];
    std::snprintf(text, sizeof text, "tension %.1f N", p.tensionN);
    ImGui::ProgressBar(static_cast<float>(frac), ImVec2(-1.0f, 0.0f), text);
    ImGui::PopStyleColor();
    // Line wear: how close the worst segment is to parting (amber, red near the end).
    const double wear = std::clamp(p.lineWearFraction, 0.0, 1.0);
    ImGui::PushStyleColor(ImGuiCol_PlotHistogram, wear < 0.5 ? ImVec4(0.55f, 0.55f, 0.6f, 1) : wear < 0.8 ? ImVec4(0.9f, 0.65f, 0.1f, 1) : ImVec4(0.9f, 0.2f, 0.15f, 1));
    std::snprintf(text, sizeof text, "line wear %.0f %%", 100.0 * wear);
    ImGui::ProgressBar(static_cast<float>(wear), ImVec2(-1.0f, 0.0f), text);
    ImGui::PopStyleColor();
    ImGui::End();
  }
}

MatchResultsActions DebugUi::matchResults(const MatchResultsData& d) {
  MatchResultsActions a;
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  // To the right of the middle, where the match view leaves sky: the kites (framed about
  // the centre) stay visible behind it.
  ImGui::SetNextWindowPos(ImVec2(vp->WorkPos.x + 0.97f * vp->WorkSize.x, vp->WorkPos.y + 0.2f * vp->WorkSize.y), ImGuiCond_Always, ImVec2(1.0f, 0.0f));
  ImGui::SetNextWindowBgAlpha(0.8f);
  ImGui::Begin("Results", nullptr, ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoMove);
  ImGui::SetWindowFontScale(1.6f);
  ImGui::TextColored(ImVec4(1.0f, 0.85f, 0.3f, 1.0f), "%s", d.title.c_str());
  ImGui::SetWindowFontScale(1.0f);
  if (!d.subtitle.empty()) ImGui::TextUnformatted(d.subtitle.c_str());
  ImGui::Separator();
  if (ImGui::BeginTable("##results", 6, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingFixedFit)) {
    for (const char* head : {"flyer", "state", "out at", "cuts", "flown", "score"}) ImGui::TableSetupColumn(head);
    ImGui::TableHeadersRow();
    for (const MatchResultRow& r : d.rows) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextColored(toImVec4(r.colour), "%s%s", r.name.c_str(), r.winner ? "  *" : "");
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(r.state.c_str());
      ImGui::TableNextColumn();
      if (r.outAtS >= 0.0) ImGui::Text("%.1f s", r.outAtS);
      else ImGui::TextUnformatted("-");
      ImGui::TableNextColumn();
      ImGui::Text("%d", r.cuts);
      ImGui::TableNextColumn();
      ImGui::Text("%.1f s", r.flownS);
      ImGui::TableNextColumn();
      ImGui::Text("%.0f", r.score);
    }
    ImGui::EndTable();
  }
  ImGui::Separator();
  if (ImGui::Button("Replay [R]")) a.replay = true;
  ImGui::SameLine();
  if (ImGui::Button("Quit [Q]")) a.quit = true;
  ImGui::End();
  return a;
}

bool DebugUi::overlayPanel(OverlaySet& overlays, OverlayContext& context) {
  bool changed = false;
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(ImVec2(vp->WorkPos.x + vp->WorkSize.x - 10.0f, vp->WorkPos.y + 10.0f), ImGuiCond_FirstUseEver, ImVec2(1.0f, 0.0f));
  ImGui::SetNextWindowCollapsed(true, ImGuiCond_FirstUseEver);
  // A fixed width (height fitted on first use): collapsed, the title bar stays short.
  ImGui::SetNextWindowSize(ImVec2(200.0f, 0.0f), ImGuiCond_FirstUseEver);
  ImGui::Begin("Overlays", nullptr);
  for (std::size_t i = 0; i < kOverlayNames.size(); ++i) {
    const std::string name(kOverlayNames[i]);
    changed |= ImGui::Checkbox(name.c_str(), overlays.flag(i));
  }
  float h = static_cast<float>(context.windSliceHeightM);
  if (ImGui::SliderFloat("wind slice (m)", &h, 0.0f, 60.0f, "%.1f")) context.windSliceHeightM = h;
  ImGui::End();
  return changed;
}

MenuActions DebugUi::menu(MenuState& s, const std::vector<std::string>& kites, const std::vector<std::string>& environments,
                          const std::vector<std::string>& devices, const std::vector<std::string>& cameras) {
  MenuActions a;
  ImGui::SetNextWindowPos(ImVec2(10.0f, 10.0f), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowCollapsed(true, ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(300.0f, 0.0f), ImGuiCond_FirstUseEver);
  ImGui::Begin("Free flight", nullptr);
  combo("kite", s.kite, kites);
  combo("environment", s.environment, environments);
  ImGui::SliderFloat("wind (m/s)", &s.windSpeedMps, 0.0f, 20.0f, "%.1f");
  ImGui::SliderFloat("wind toward (deg)", &s.windDirectionDeg, -180.0f, 180.0f, "%.0f");
  if (ImGui::Button("Fly these")) a.apply = true;
  ImGui::SameLine();
  if (ImGui::Button("Relaunch [R]")) a.reset = true;
  ImGui::Separator();
  a.deviceChanged = combo("device", s.device, devices);
  a.cameraChanged = combo("camera [C]", s.camera, cameras);
  if (ImGui::Checkbox("paused [P]", &s.paused)) a.pauseChanged = true;
  ImGui::SameLine();
  if (ImGui::Button("step [N]")) a.step = true;
  ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyle().Colors[ImGuiCol_TextDisabled]);
  ImGui::TextWrapped("drag: move hand  wheel: in/out  W/S: reel out/in  Space: clutch");
  ImGui::PopStyleColor();
  ImGui::End();
  return a;
}

MenuActions DebugUi::matchMenu(MenuState& s, const std::vector<std::string>& cameras) {
  MenuActions a;
  ImGui::SetNextWindowPos(ImVec2(10.0f, 10.0f), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowCollapsed(true, ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(300.0f, 0.0f), ImGuiCond_FirstUseEver);
  ImGui::Begin("Match", nullptr);
  a.cameraChanged = combo("camera [C]", s.camera, cameras);
  if (ImGui::Checkbox("paused [P]", &s.paused)) a.pauseChanged = true;
  ImGui::SameLine();
  if (ImGui::Button("step [N]")) a.step = true;
  ImGui::SameLine();
  if (ImGui::Button("restart [R]")) a.reset = true;
  ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyle().Colors[ImGuiCol_TextDisabled]);
  ImGui::TextWrapped("player 1: drag: move hand  wheel: in/out  W/S: reel out/in  Space: clutch");
  ImGui::PopStyleColor();
  ImGui::End();
  return a;
}

void DebugUi::plots(const History& tensionN, const History& altitudeM, const History& alphaDeg) {
  ImGui::SetNextWindowPos(ImVec2(10.0f, 40.0f), ImGuiCond_FirstUseEver);
  ImGui::Begin("Plots", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
  auto plot = [&](const char* label, const History& h, const char* unit) {
    h.values(m_scratch);
    char text[48];
    std::snprintf(text, sizeof text, "%.2f %s", h.latest(), unit);
    ImGui::PlotLines(label, m_scratch.data(), static_cast<int>(m_scratch.size()), 0, text, FLT_MAX, FLT_MAX, ImVec2(300.0f, 60.0f));
  };
  plot("tension", tensionN, "N");
  plot("altitude", altitudeM, "m");
  plot("alpha", alphaDeg, "deg");
  ImGui::End();
}

void DebugUi::curves(const CoefficientCurves& c, double alphaDeg, double cl, double cd) {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(ImVec2(vp->WorkPos.x + vp->WorkSize.x - 10.0f, vp->WorkPos.y + 40.0f), ImGuiCond_FirstUseEver, ImVec2(1.0f, 0.0f));
  ImGui::Begin("Coefficients", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
  const ImVec2 size(300.0f, 150.0f);
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  ImDrawList* draw = ImGui::GetWindowDrawList();
  draw->AddRectFilled(origin, ImVec2(origin.x + size.x, origin.y + size.y), IM_COL32(20, 20, 30, 200));
  // Axes: α 0–90° across, coefficient 0–2.5 up.
  const float maxC = 2.5f;
  auto at = [&](float a, float v) { return ImVec2(origin.x + a / 90.0f * size.x, origin.y + size.y - std::clamp(v / maxC, 0.0f, 1.0f) * size.y); };
  for (std::size_t i = 1; i < c.alphaDeg.size(); ++i) {
    draw->AddLine(at(c.alphaDeg[i - 1], c.cl[i - 1]), at(c.alphaDeg[i], c.cl[i]), IM_COL32(90, 200, 255, 255), 1.5f);
    draw->AddLine(at(c.alphaDeg[i - 1], c.cd[i - 1]), at(c.alphaDeg[i], c.cd[i]), IM_COL32(255, 140, 60, 255), 1.5f);
  }
  // The operating point on both curves.
  const auto a = static_cast<float>(std::clamp(alphaDeg, 0.0, 90.0));
  draw->AddLine(at(a, 0.0f), at(a, maxC), IM_COL32(255, 255, 255, 90));
  draw->AddCircleFilled(at(a, static_cast<float>(cl)), 4.0f, IM_COL32(90, 200, 255, 255));
  draw->AddCircleFilled(at(a, static_cast<float>(cd)), 4.0f, IM_COL32(255, 140, 60, 255));
  ImGui::Dummy(size);
  ImGui::Text("alpha %.1f deg  CL %.2f (blue)  CD %.2f (orange)", alphaDeg, cl, cd);
  ImGui::End();
}

void DebugUi::timings(const TimingData& t) {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(ImVec2(vp->WorkPos.x + vp->WorkSize.x - 10.0f, vp->WorkPos.y + vp->WorkSize.y - 10.0f), ImGuiCond_FirstUseEver, ImVec2(1.0f, 1.0f));
  ImGui::Begin("Timings", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
  ImGui::Text("sim   %.1f us/step", t.simUsPerStep);
  ImGui::Text("frame %.2f ms (%.0f fps)", t.frameMs, t.frameMs > 0.0 ? 1000.0 / t.frameMs : 0.0);
  ImGui::Text("haptic %.0f Hz", t.hapticHz);
  ImGui::Text("steps %llu  doubled %llu  dropped %llu", static_cast<unsigned long long>(t.simSteps),
              static_cast<unsigned long long>(t.doubledSteps), static_cast<unsigned long long>(t.droppedSteps));
  ImGui::End();
}

void DebugUi::labels(const DebugFrame& frame, const std::function<std::optional<Vec2>(const Vec3&)>& project, const char* skipChannel) {
  ImDrawList* draw = ImGui::GetForegroundDrawList();
  for (const DebugLabel& l : frame.labels) {
    if (skipChannel != nullptr && l.channel == skipChannel) continue;
    const auto p = project(l.position);
    if (!p) continue;
    const ImVec2 at(static_cast<float>(p->x()), static_cast<float>(p->y()));
    draw->AddText(ImVec2(at.x + 1.0f, at.y + 1.0f), IM_COL32(0, 0, 0, 200), l.text.c_str());
    draw->AddText(at, toImColour(l.color), l.text.c_str());
  }
}

void DebugUi::notify(const std::string& message, double nowS, double seconds) {
  m_message = message;
  m_messageUntilS = nowS + seconds;
}

void DebugUi::endFrame(double nowS) {
  if (!m_message.empty() && nowS < m_messageUntilS) {
    const ImGuiViewport* vp = ImGui::GetMainViewport();
    ImGui::SetNextWindowPos(ImVec2(vp->WorkPos.x + 0.5f * vp->WorkSize.x, vp->WorkPos.y + 10.0f), ImGuiCond_Always, ImVec2(0.5f, 0.0f));
    ImGui::SetNextWindowBgAlpha(0.7f);
    ImGui::Begin("##message", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoInputs);
    ImGui::TextColored(ImVec4(1.0f, 0.85f, 0.4f, 1.0f), "%s", m_message.c_str());
    ImGui::End();
  }
  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

}  // namespace tako::debug
