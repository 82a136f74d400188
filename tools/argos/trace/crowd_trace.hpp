// forage's tracing loop functions for the ARGoS reference (docs/fidelity.md,
// "Where the crowd diverges"): a plugin's own loop functions, unchanged, plus
// a line per robot per traced tick with what its body did. One template for
// CPFA-ARGoS and DDSA-ARGoS (cpfa_crowd_trace.cpp, ddsa_crowd_trace.cpp: the
// two plugins each have a BaseController of their own, so one library cannot
// hold both). Built by tools/argos/build.sh --trace; selected by
// tools/argos/trace.sh.
//
// Environment: FORAGE_TRACE_FILE (the CSV to write), FORAGE_TRACE_TICKS (the
// last tick traced, default 9600 = 10 minutes at 16 ticks/s; the file's first
// line gives the clock, `# ticks_per_second N`) and, optionally,
// FORAGE_TRACE_RESOURCES: a CSV of x,y (forage_trace.py --resources-out) that
// replaces the plugin's own placement, so both simulators run one layout and
// their runs can be compared layout by layout; FORAGE_TRACE_LAYOUT_OUT: where
// to write the layout the run starts from (x,y), the plugin's own or the above.
#pragma once
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>

#include <argos3/core/simulator/simulator.h>
#include <argos3/core/simulator/space/space.h>
#include <argos3/plugins/robots/foot-bot/control_interface/ci_footbot_proximity_sensor.h>
#include <argos3/plugins/robots/foot-bot/simulator/footbot_entity.h>

// Plugin: the plugin's loop functions (FoodList, FoodColoringList and
// FoodItemCount protected members, as both plugins have them); Controller: its
// controller (IsHoldingFood, GetMovementState).
template <class Plugin, class Controller>
class CrowdTrace : public Plugin {
 public:
  void Init(argos::TConfigurationNode& tree) override {
    Plugin::Init(tree);
    const char* resources = std::getenv("FORAGE_TRACE_RESOURCES");
    if (resources && *resources) place_resources_from(resources);
    const char* layout = std::getenv("FORAGE_TRACE_LAYOUT_OUT");
    if (layout && *layout) write_layout(layout);
    const char* path = std::getenv("FORAGE_TRACE_FILE");
    const char* ticks = std::getenv("FORAGE_TRACE_TICKS");
    last_tick_ = ticks ? std::strtoul(ticks, nullptr, 10) : 9600;
    file_ = std::fopen(path ? path : "trace.csv", "w");
    if (!file_) return;
    // The clock first, so a reader never assumes one: DDSA-ARGoS runs at 32 ticks/s, CPFA-ARGoS at 16.
    std::fprintf(file_, "# ticks_per_second %g\n", argos::CPhysicsEngine::GetInverseSimulationClockTick());
    std::fputs("tick,robot,x,y,heading,carrying,move,proximity_x,proximity_y,sensors_hit\n", file_);
  }

  void PostStep() override {
    Plugin::PostStep();
    const argos::UInt32 tick = this->GetSpace().GetSimulationClock();
    if (!file_ || tick > last_tick_) return;
    for (auto& [id, entity] : this->GetSpace().GetEntitiesByType("foot-bot")) {
      auto& footbot = *argos::any_cast<argos::CFootBotEntity*>(entity);
      write_robot(tick, footbot);
    }
    if (tick == last_tick_) std::fflush(file_);
  }

  void PostExperiment() override {
    Plugin::PostExperiment();
    if (file_) std::fclose(file_);
    file_ = nullptr;
  }

 private:
  void place_resources_from(const char* path) {
    std::ifstream file(path);
    if (!file) throw std::runtime_error(std::string("FORAGE_TRACE_RESOURCES: cannot read ") + path);
    this->FoodList.clear();
    this->FoodColoringList.clear();
    std::string line;
    while (std::getline(file, line)) {
      double x = 0, y = 0;
      if (line.empty() || line[0] == '#' || std::sscanf(line.c_str(), "%lf,%lf", &x, &y) != 2) continue;
      this->FoodList.emplace_back(x, y);
      this->FoodColoringList.push_back(argos::CColor::BLACK);
    }
    this->FoodItemCount = this->FoodList.size();
  }

  void write_layout(const char* path) const {
    std::FILE* file = std::fopen(path, "w");
    if (!file) throw std::runtime_error(std::string("FORAGE_TRACE_LAYOUT_OUT: cannot write ") + path);
    std::fputs("x,y\n", file);
    for (const auto& food : this->FoodList) std::fprintf(file, "%.9g,%.9g\n", food.GetX(), food.GetY());
    std::fclose(file);
  }

  void write_robot(argos::UInt32 tick, argos::CFootBotEntity& footbot) {
    const auto& anchor = footbot.GetEmbodiedEntity().GetOriginAnchor();
    argos::CRadians yaw, pitch, roll;
    anchor.Orientation.ToEulerAngles(yaw, pitch, roll);
    auto& controller = dynamic_cast<Controller&>(footbot.GetControllableEntity().GetController());
    const auto& readings =
        controller.template GetSensor<argos::CCI_FootBotProximitySensor>("footbot_proximity")->GetReadings();
    argos::CVector2 sum;
    int hit = 0;
    for (const auto& reading : readings) {
      sum += argos::CVector2(reading.Value, reading.Angle);
      hit += reading.Value > 0;
    }
    sum /= readings.size();
    const std::string& name = footbot.GetId();
    std::fprintf(file_, "%u,%s,%.6f,%.6f,%.6f,%d,%zu,%.6g,%.6g,%d\n", tick, name.substr(name.find('_') + 1).c_str(),
                 anchor.Position.GetX(), anchor.Position.GetY(), yaw.GetValue(), controller.IsHoldingFood() ? 1 : 0,
                 controller.GetMovementState(), sum.GetX(), sum.GetY(), hit);
  }

  std::FILE* file_ = nullptr;
  argos::UInt32 last_tick_ = 9600;
};
