#include "table1_view.hpp"

#include <algorithm>
#include <cstdio>

#include <imgui.h>

namespace demo {

namespace ex = steadyhand::experiments;

void draw_table1(const ex::Table1& table) {
  ImGui::TextUnformatted(ex::kTable1Caption);
  const ImGuiTableFlags flags = ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg |
                                ImGuiTableFlags_SizingFixedFit | ImGuiTableFlags_NoHostExtendX;
  if (!ImGui::BeginTable("table1", 1 + ex::kTable1Columns, flags)) return;
  // The first time column does not clip, so the spanning header reads across the time columns
  // (an ImGui 1.86 table has no merged cells).
  // Each column as wide as its header (wider than any time below it) from the first frame on:
  // an auto-fitted column is measured during its first frame and drawn collapsed in it.
  auto width = [](const char* text) { return ImGui::CalcTextSize(text).x; };
  ImGui::TableSetupColumn(ex::kTable1StubHeader, ImGuiTableColumnFlags_WidthFixed,
                          width(ex::kTable1StubHeader));
  for (int c = 0; c < ex::kTable1Columns; ++c) {
    const char* header = ex::kTable1ColumnHeaders[static_cast<size_t>(c)];
    ImGui::TableSetupColumn(
        header,
        ImGuiTableColumnFlags_WidthFixed |
            (c == 0 ? ImGuiTableColumnFlags_NoClip : ImGuiTableColumnFlags_None),
        std::max(width(header), width("0000.00")));
  }
  ImGui::TableNextRow(ImGuiTableRowFlags_Headers);
  ImGui::TableSetColumnIndex(1);
  ImGui::TextUnformatted(ex::kTable1Spanner);
  ImGui::TableHeadersRow();
  for (int r = 0; r < ex::kTable1Rows; ++r) {
    ImGui::TableNextRow();
    ImGui::TableSetColumnIndex(0);
    ImGui::TextUnformatted(ex::kTable1RowNames[static_cast<size_t>(r)]);
    for (int c = 0; c < ex::kTable1Columns; ++c) {
      ImGui::TableSetColumnIndex(1 + c);
      char text[32];
      std::snprintf(text, sizeof text, "%.2f", ex::table1_value(table, r, c));
      // Right-aligned, as the paper prints numbers.
      float pad = ImGui::GetContentRegionAvail().x - ImGui::CalcTextSize(text).x;
      if (pad > 0) ImGui::SetCursorPosX(ImGui::GetCursorPosX() + pad);
      ImGui::TextUnformatted(text);
    }
  }
  ImGui::EndTable();
  ImGui::Text("n = %d trials; SD is the sample SD", table.total.n);
}

}  // namespace demo
