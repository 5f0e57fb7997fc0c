#include "runtime/view/operator_panel.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace hmpc {
namespace {

// The panel's sections, in order.
enum Section { kPlanner = 0, kCosts = 1, kWeights = 2, kParameters = 3 };

mjuiDef Item(int type, const std::string& name, int state, void* data, const std::string& other) {
  mjuiDef d{};
  d.type = type;
  std::snprintf(d.name, sizeof(d.name), "%s", name.c_str());
  d.state = state;
  d.pdata = data;
  std::snprintf(d.other, sizeof(d.other), "%s", other.c_str());
  return d;
}

std::string Range(double low, double high) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.6g %.6g", low, high);
  return text;
}

}  // namespace

OperatorPanel::OperatorPanel(const BehaviorLibrary* library, int rect_id) : library_(library) {
  std::memset(&ui_, 0, sizeof(ui_));
  ui_.spacing = mjui_themeSpacing(0);
  ui_.color = mjui_themeColor(0);
  ui_.rectid = rect_id;
  ui_.auxid = 0;
  ui_.radiocol = 1;
  if (library_) {
    for (const ParameterDefinition& p : library_->parameters) parameters_.emplace_back(p.value.begin(), p.value.end());
  }
}

void OperatorPanel::Build(const lcmt_planner_status& status, mjrContext* context) {
  cost_names_ = status.cost_names;
  active_cost_ = status.active_cost;
  term_names_ = status.term_name;
  const auto active = std::find(cost_names_.begin(), cost_names_.end(), active_cost_);
  cost_choice_ = active == cost_names_.end() ? 0 : static_cast<int>(active - cost_names_.begin());
  const int cost = library_ ? library_->CostIndex(active_cost_) : -1;

  const int scroll = ui_.scroll;
  std::memset(ui_.sect, 0, sizeof(ui_.sect));
  ui_.nsect = 0;
  std::vector<mjuiDef> defs;
  defs.push_back(Item(mjITEM_SECTION, "Planner", 1, nullptr, ""));
  defs.push_back(Item(mjITEM_BUTTON, "Pause", 1, nullptr, ""));
  defs.push_back(Item(mjITEM_BUTTON, "Resume", 1, nullptr, ""));
  defs.push_back(Item(mjITEM_CHECKINT, "Contacts", 1, &toggles_.contacts, ""));
  defs.push_back(Item(mjITEM_CHECKINT, "Plan", 1, &toggles_.plan, ""));
  defs.push_back(Item(mjITEM_CHECKINT, "Ghost", 1, &toggles_.ghost, ""));
  defs.push_back(Item(mjITEM_CHECKINT, "Truth", 1, &toggles_.truth, ""));
  defs.push_back(Item(mjITEM_SECTION, "Cost", 1, nullptr, ""));
  std::string names;
  for (size_t i = 0; i < cost_names_.size() && i < mjMAXUIMULTI; i++) names += (i ? "\n" : "") + cost_names_[i];
  defs.push_back(Item(mjITEM_RADIO, "", 1, &cost_choice_, names));
  defs.push_back(Item(mjITEM_SECTION, "Weights of " + active_cost_, 1, nullptr, ""));
  for (size_t k = 0; k < term_names_.size() && k < mjMAXUIITEM; k++) {
    weights_[k] = k < status.term_weight.size() ? status.term_weight[k] : 0;
    double low = 0, high = std::max(1.0, 10 * weights_[k]);
    if (cost >= 0 && k < library_->costs[cost].terms.size() && library_->costs[cost].terms[k].name == term_names_[k]) {
      low = library_->costs[cost].terms[k].weight_min;
      high = std::min(library_->costs[cost].terms[k].weight_max, std::max(1.0, 100 * library_->costs[cost].terms[k].weight));
    }
    defs.push_back(Item(mjITEM_SLIDERNUM, term_names_[k], 1, &weights_[k], Range(low, high)));
  }
  if (library_ && !library_->parameters.empty()) {
    defs.push_back(Item(mjITEM_SECTION, "Parameters", 0, nullptr, ""));
    for (size_t p = 0; p < library_->parameters.size() && p < mjMAXUIITEM; p++) {
      const ParameterDefinition& d = library_->parameters[p];
      const bool slider = parameters_[p].size() == 1 && std::isfinite(d.min) && std::isfinite(d.max) &&
                          d.max - d.min < 1e6;
      if (slider) {
        defs.push_back(Item(mjITEM_SLIDERNUM, d.name, 1, parameters_[p].data(), Range(d.min, d.max)));
      } else if (parameters_[p].size() <= mjMAXUIEDIT) {
        defs.push_back(Item(mjITEM_EDITNUM, d.name, 1, parameters_[p].data(), std::to_string(parameters_[p].size())));
      }
    }
  }
  defs.push_back(Item(mjITEM_END, "", 0, nullptr, ""));
  mjui_add(&ui_, defs.data());
  mjui_resize(&ui_, context);
  // The panel draws into an offscreen buffer of its own, sized for all its sections open.
  mjr_addAux(ui_.auxid, ui_.width, ui_.maxheight, ui_.spacing.samples, context);
  ui_.scroll = scroll;
  built_ = true;
}

void OperatorPanel::Update(const lcmt_planner_status& status, bool editing, const mjuiState& state,
                           mjrContext* context) {
  // Redrawing the panel's buffer costs about as much as the scene; it is redrawn only when what it shows changed
  // (mjui_event redraws what an event changes).
  bool changed = false;
  if (!built_ || status.cost_names != cost_names_ || status.active_cost != active_cost_ ||
      status.term_name != term_names_) {
    Build(status, context);
    changed = true;
  } else if (!editing) {
    for (size_t k = 0; k < term_names_.size() && k < status.term_weight.size() && k < mjMAXUIITEM; k++) {
      changed = changed || weights_[k] != status.term_weight[k];
      weights_[k] = status.term_weight[k];
    }
    // The parameters as the planner has them now (the operator's changes and the transitions' alterations).
    if (library_ && status.spec_hash == library_->content_hash &&
        static_cast<int>(status.parameters.size()) == library_->parameter_dim) {
      for (size_t p = 0; p < parameters_.size(); p++) {
        for (size_t i = 0; i < parameters_[p].size(); i++) {
          const double v = status.parameters[library_->parameters[p].offset + i];
          changed = changed || parameters_[p][i] != v;
          parameters_[p][i] = v;
        }
      }
    }
    const auto active = std::find(cost_names_.begin(), cost_names_.end(), active_cost_);
    const int choice = active == cost_names_.end() ? 0 : static_cast<int>(active - cost_names_.begin());
    changed = changed || choice != cost_choice_;
    cost_choice_ = choice;
  }
  if (changed || state.rect[ui_.rectid].height != drawn_height_) {
    mjui_update(-1, -1, &ui_, &state, context);
    drawn_height_ = state.rect[ui_.rectid].height;
  }
}

std::optional<lcmt_operator_command> OperatorPanel::Event(mjuiState* state, mjrContext* context) {
  if (!built_) return std::nullopt;
  const mjuiItem* item = mjui_event(&ui_, state, context);
  if (!item) return std::nullopt;
  lcmt_operator_command c{};  // generated LCM types leave members unset
  switch (item->sectionid) {
    case kPlanner:
      if (item->itemid > 1) return std::nullopt;  // a display toggle: mjui has set it
      c.kind = item->itemid == 0 ? lcmt_operator_command::PAUSE : lcmt_operator_command::RESUME;
      return c;
    case kCosts:
      if (cost_choice_ < 0 || cost_choice_ >= static_cast<int>(cost_names_.size())) return std::nullopt;
      c.kind = lcmt_operator_command::SWITCH_COST;
      c.cost = cost_names_[cost_choice_];
      return c;
    case kWeights:
      if (item->itemid >= static_cast<int>(term_names_.size())) return std::nullopt;
      c.kind = lcmt_operator_command::SET_WEIGHT;
      c.cost = active_cost_;
      c.term = term_names_[item->itemid];
      c.values = {weights_[item->itemid]};
      return c;
    case kParameters: {
      // Items are added in parameter order, skipping those too long to edit.
      int index = -1;
      for (size_t p = 0, shown = 0; p < parameters_.size(); p++) {
        if (parameters_[p].size() > mjMAXUIEDIT) continue;
        if (static_cast<int>(shown++) == item->itemid) index = static_cast<int>(p);
      }
      if (index < 0) return std::nullopt;
      c.kind = lcmt_operator_command::SET_PARAMETER;
      c.parameter = library_->parameters[index].name;
      c.values.assign(parameters_[index].begin(), parameters_[index].end());
      return c;
    }
    default:
      return std::nullopt;
  }
}

std::vector<std::pair<std::string, mjrRect>> OperatorPanel::Layout(const mjuiState& state, int window_height) const {
  // mjui's item rectangles are in the panel's own pixels from its top (y down, less the scroll); the panel's
  // rectangle in the window is from the window's bottom left.
  std::vector<std::pair<std::string, mjrRect>> layout;
  const mjrRect panel = state.rect[ui_.rectid];
  const int panel_top = window_height - (panel.bottom + panel.height);
  for (int s = 0; s < ui_.nsect; s++) {
    const mjuiSection& section = ui_.sect[s];
    for (int i = 0; i < section.nitem; i++) {
      const mjuiItem& item = section.item[i];
      const mjrRect r = item.rect;
      mjrRect window;
      window.left = panel.left + r.left;
      window.width = r.width;
      window.height = r.height;
      window.bottom = panel_top + (ui_.height - r.bottom - r.height) - ui_.scroll;  // the top edge, from the top
      if (item.type == mjITEM_RADIO) {
        // The menu: one row per cost, of equal height (one column).
        const int rows = std::max<int>(1, static_cast<int>(std::min<size_t>(cost_names_.size(), mjMAXUIMULTI)));
        for (int row = 0; row < rows; row++) {
          mjrRect r = window;
          r.height = window.height / rows;
          r.bottom = window.bottom + row * window.height / rows;
          layout.emplace_back(std::string("Cost/") + cost_names_[row], r);
        }
        continue;
      }
      layout.emplace_back(std::string(section.name) + "/" + item.name, window);
    }
  }
  return layout;
}

}  // namespace hmpc
