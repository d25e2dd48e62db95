#pragma once
/// summary.json figures and the PDF report of a design (skinbot design, and the design
/// stage of skinbot run).
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/timer.h"
#include "design/design_robot.h"
#include "report/plot/line_plot.h"

namespace skinbot::pipeline {

/// The design's figures, named plainly: joints, skin_vertices, skin_tets, glue_vertices,
/// weight_kg, skin_mass_kg, skeleton_mass_kg, payload_kg, min_clearance_m,
/// required_clearance_m, clearance_ok, min_dihedral_deg, inverted_tets, sole_patches,
/// skin_pieces, folding_regions, links (mass, COM, inertia), bom, warnings; plus the
/// robot summary (robotSummary) of the designed robot.
nlohmann::json designSummary(const design::DesignedRobot& d);

/// The design section of a report (the template's {{#design}} data) with its figures
/// rendered into out_dir/renders, and the tet-quality plot it names ("tet_quality").
struct DesignReportSection {
  nlohmann::json data;
  report::LinePlot tet_quality;
};
DesignReportSection renderDesignSection(const design::DesignedRobot& d,
                                        const nlohmann::json& summary,
                                        const std::filesystem::path& out_dir);

/// Histogram of the skin's dihedral angles (share per 10 degrees).
report::LinePlot tetQualityPlot(const design::SkinShellQuality& q);

/// The report's "Run time" table ({stage, seconds} rows, the template's stage_times) in the
/// order the stages ran, the seconds as text to 10 ms ("2.36", "0.00"): a column of
/// stage times reads best with fixed decimals.
nlohmann::json stageTimesTable(const StageTimes& times);

/// Writes the design's files into `out`: robot/ (URDF with the parts' masses, body and skin
/// STL, skin VTK and MSH), parts/ (link and bracing STLs, bom.csv), skin/ (pieces and molds).
/// Returns the file list ({path, what}) for summary.json.
nlohmann::json writeDesignFiles(const design::DesignedRobot& d, const std::filesystem::path& out);

/// Renders the design figures into out_dir/renders (skeletal line, parts in the skin, glue
/// vertices, sole patches, skin cross-sections) and writes the design report PDF from
/// report_templates/design_report.mustache. `summary` is designSummary's result (with
/// "files"); `times` the stage times shown in the report.
void writeDesignReport(const design::DesignedRobot& d, const nlohmann::json& summary,
                       const std::filesystem::path& out_dir, const std::filesystem::path& pdf,
                       const StageTimes& times);

}  // namespace skinbot::pipeline
