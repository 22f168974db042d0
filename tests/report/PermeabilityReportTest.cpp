// Tests report/src/PermeabilityReport.cpp: the Zick & Homsy (1982) and Kozeny–Carman
// references, file patterns, missing and unconverged runs, Richardson extrapolation (Celik et
// al. 2008) on manufactured series, the written report, its checks and its gnuplot plots, and a
// run's permeability tensor, and the pictures (drawn, or a line saying why not).
#include "packfoam/core/AtomicFile.hpp"
#include "packfoam/core/Dictionary.hpp"
#include "packfoam/core/Error.hpp"
#include "packfoam/core/Json.hpp"
#include "packfoam/core/Log.hpp"
#include "packfoam/core/Packing.hpp"
#include "packfoam/core/PermeabilityRecord.hpp"
#include "packfoam/core/VtkWriter.hpp"
#include "packfoam/report/PermeabilityReport.hpp"

#include <gtest/gtest.h>

#include "TestSupport.hpp"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>

using namespace packfoam;
using namespace packfoam::report;
namespace fs = std::filesystem;

namespace {

Packing simpleCubic(double c, bool periodic, int count = 1)
{
    Packing p;
    p.box.length = {1e-3, 1e-3, 1e-3};
    p.box.periodic = {periodic, periodic, periodic};
    const double r = std::cbrt(3 * c / (4 * std::numbers::pi * count)) * 1e-3;
    for (int i = 0; i < count; ++i) p.spheres.push_back({{2.5e-4 + 5e-4 * i, 5e-4, 5e-4}, r});
    return p;
}

/// Each test's case folder (dir_, removed after it, whatever the test's outcome).
class PermeabilityReport : public test::CaseFolderTest {};
class PermeabilityReportPictures : public test::CaseFolderTest {};
class PermeabilityReportErrorReference : public test::CaseFolderTest {};

/// A run's record with the required keys (porosity 0.784, flow along z).
PermeabilityRecord record(const std::string& method, double k, bool converged, double wallTime)
{
    PermeabilityRecord r;
    r.method = method;
    r.permeability = k;
    r.porosity = 0.784;
    r.flowDirection = "z";
    r.converged = converged;
    r.wallTime = wallTime;
    return r;
}

/// A simpleFoam run's record at a background mesh of `background` cells along the longest edge.
PermeabilityRecord foamRecord(double k, int background)
{
    PermeabilityRecord r = record("openfoam-simpleFoam", k, true, 30);
    r.resolution = RecordMeasure{static_cast<double>(background), "background mesh cells along the box's longest edge"};
    return r;
}

/// An LBM run's record, as lbmPermeability fills it.
PermeabilityRecord lbmRecord(int resolution, double k, bool converged, double wallTime, const std::string& collision = "TRT")
{
    PermeabilityRecord r = record("lbm", k, converged, wallTime);
    r.variant = collision;
    r.steps = RecordMeasure{1000, "lattice Boltzmann time steps"};
    r.resolution = RecordMeasure{static_cast<double>(resolution), "lattice nodes along the box's longest edge"};
    r.extra["collision"] = collision;
    r.extra["precision"] = "double";
    return r;
}

fs::path lbmFile(const fs::path& caseDir) { return caseDir / "postProcessing" / "lbmPermeability" / "permeability.json"; }
fs::path foamFile(const fs::path& caseDir) { return caseDir / "postProcessing" / "foamPermeability" / "permeability.json"; }

// A permeability.json as lbmPermeability writes it.
void writeLbmRun(const fs::path& caseDir, int resolution, double k, bool converged, double wallTime,
                 const std::string& collision = "TRT")
{
    writeJson(lbmFile(caseDir), lbmRecord(resolution, k, converged, wallTime, collision).toJson());
}

/// Converged simpleFoam rows of the given k at the given backgrounds, one series.
std::vector<ReportRow> simpleFoamSeries(const std::vector<double>& k, const std::vector<int>& background)
{
    std::vector<ReportRow> rows;
    for (std::size_t i = 0; i < k.size(); ++i) {
        ReportRow r;
        r.name = "foam-" + std::to_string(background[i]);
        r.series = "openfoam-simpleFoam";
        r.converged = true;
        r.resolution = background[i];
        r.permeability = k[i];
        rows.push_back(r);
    }
    return rows;
}

} // namespace

TEST_F(PermeabilityReport, ZickHomsyDragMatchesTheirTableAndTheDiluteSeries)
{
    // At the table's points the drag is theirs; the dilute series agrees with the table at
    // c = 0.027 and 0.064 to the 0.1-0.5 % the series is known for.
    EXPECT_NEAR(zickHomsyDrag(0.216), 7.442, 1e-9);
    EXPECT_NEAR(zickHomsyDrag(0.343), 15.4, 1e-9);
    EXPECT_NEAR(zickHomsyDrag(0.027) / 2.008, 1.0, 5e-3);
    EXPECT_NEAR(zickHomsyDrag(0.064) / 2.810, 1.0, 5e-3);
    // Monotone and continuous across the switch from series to table at c = 0.125.
    EXPECT_NEAR(zickHomsyDrag(0.1249999) / zickHomsyDrag(0.125), 1.0, 5e-3);
    double last = 0;
    for (double c = 0.01; c < 0.52; c += 0.01) {
        EXPECT_GT(zickHomsyDrag(c), last) << "c = " << c;
        last = zickHomsyDrag(c);
    }
    EXPECT_THROW(zickHomsyDrag(0.6), InputError);
    EXPECT_THROW(zickHomsyDrag(0.0), InputError);
}

TEST_F(PermeabilityReport, SimpleCubicReferenceIsZickHomsysKOverASquared)
{
    const Packing p = simpleCubic(0.216, true);
    const ReferenceValue r = referenceFromPacking("zickHomsy", p);
    const double a = p.spheres[0].radius;
    EXPECT_NEAR(r.permeability / (a * a), 0.13824, 2e-4); // Zick & Homsy (1982), Table 2
    // Darcy's law for one sphere per cell: k = L³/(6π a K)
    EXPECT_NEAR(r.permeability, 1e-9 / (6 * std::numbers::pi * a * zickHomsyDrag(p.volumeFraction())), 1e-6 * r.permeability);
    EXPECT_NE(r.source.find("Zick"), std::string::npos);
}

TEST_F(PermeabilityReport, ZickHomsyRefusesWhatIsNotASimpleCubicArray)
{
    EXPECT_THROW(referenceFromPacking("zickHomsy", simpleCubic(0.2, false)), InputError);
    EXPECT_THROW(referenceFromPacking("zickHomsy", simpleCubic(0.2, true, 2)), InputError);
    EXPECT_THROW(referenceFromPacking("ergun", simpleCubic(0.2, true)), InputError);
}

TEST_F(PermeabilityReport, KozenyCarmanScalesWithDiameterSquaredAndGrowsWithPorosity)
{
    EXPECT_NEAR(kozenyCarmanPermeability(0.4, 2e-3) / kozenyCarmanPermeability(0.4, 1e-3), 4.0, 1e-12);
    EXPECT_GT(kozenyCarmanPermeability(0.45, 1e-3), kozenyCarmanPermeability(0.40, 1e-3));
    EXPECT_THROW(kozenyCarmanPermeability(1.2, 1e-3), InputError);
    // Equal spheres: the Sauter diameter is the diameter.
    const Packing p = simpleCubic(0.3, false, 2);
    const ReferenceValue r = referenceFromPacking("kozenyCarman", p);
    EXPECT_NEAR(r.permeability, kozenyCarmanPermeability(0.7, 2 * p.spheres[0].radius), 1e-9 * r.permeability);
}

TEST_F(PermeabilityReport, PatternsMatchFoldersSortedAndNothingWhenAbsent)
{
    for (int n : {24, 16, 32}) writeLbmRun(dir_ / ("lbm-" + std::to_string(n)), n, 1e-9, true, 1);
    fs::create_directories(dir_ / "other");
    const auto files = expandPattern(dir_, "lbm-*/postProcessing/lbmPermeability/permeability.json");
    ASSERT_EQ(files.size(), 3u);
    EXPECT_EQ(files[0].parent_path().parent_path().parent_path().filename(), "lbm-16");
    EXPECT_EQ(files[2].parent_path().parent_path().parent_path().filename(), "lbm-32");
    EXPECT_EQ(expandPattern(dir_, "lbm-?6/postProcessing/lbmPermeability/permeability.json").size(), 1u);
    EXPECT_TRUE(expandPattern(dir_, "foam-*/postProcessing/foamPermeability/permeability.json").empty());
    EXPECT_EQ(expandPattern(dir_, "lbm-24/postProcessing/lbmPermeability/permeability.json").size(), 1u);
}

TEST_F(PermeabilityReport, PatternMatchesComeInNaturalOrder)
{
    // Resolutions of different digit counts: 64 before 128 and 512 (a plain sort puts 64 last).
    for (int n : {512, 64, 128, 256}) writeLbmRun(dir_ / ("case-" + std::to_string(n)), n, 1e-9, true, 1);
    writeLbmRun(dir_ / "case-064b", 64, 1e-9, true, 1);
    const auto files = expandPattern(dir_, "case-*/postProcessing/lbmPermeability/permeability.json");
    std::vector<std::string> names;
    for (const auto& f : files) names.push_back(f.parent_path().parent_path().parent_path().filename().string());
    EXPECT_EQ(names, (std::vector<std::string>{"case-64", "case-064b", "case-128", "case-256", "case-512"}));
}

TEST_F(PermeabilityReport, RichardsonRecoversAManufacturedLimitAndOrder)
{
    // k(h) = k0 (1 + C h^p) with h = 1/n: the extrapolation gives k0 and the order p.
    for (double p : {1.0, 2.0}) {
        std::vector<ReportRow> rows;
        for (int n : {16, 24, 40}) {
            ReportRow r;
            r.name = "n" + std::to_string(n);
            r.series = "lbm TRT";
            r.converged = true;
            r.resolution = n;
            r.permeability = 2e-9 * (1 + 3.0 * std::pow(1.0 / n, p));
            rows.push_back(r);
        }
        ReportRow bad = rows[0]; // an unconverged run must not enter the extrapolation
        bad.resolution = 64;
        bad.converged = false;
        bad.permeability = 5e-9;
        rows.push_back(bad);
        const auto g = computeGridConvergence(rows);
        ASSERT_EQ(g.size(), 1u);
        EXPECT_NEAR(g[0].order, p, 1e-6);
        EXPECT_NEAR(g[0].extrapolated / 2e-9, 1.0, 1e-9);
        EXPECT_FALSE(g[0].oscillatory);
        EXPECT_DOUBLE_EQ(g[0].resolutions[0], 40);
        // GCI bounds the fine-grid error with the factor 1.25
        const double fineError = std::abs(*rows[2].permeability / 2e-9 - 1);
        EXPECT_NEAR(g[0].gci, 1.25 * fineError * 2e-9 / *rows[2].permeability, 1e-9);
    }
}

TEST_F(PermeabilityReport, AnOrderAboveTheSchemesIsNoErrorBound)
{
    // The randomPack meshes: k rises 2.3 % then 0.2 % over backgrounds 40/48/56 as the mesh loses
    // less fluid; the apparent order (12.5) is no discretisation error, and the report says so.
    const int n[] = {40, 48, 56};
    std::vector<ReportRow> rows = simpleFoamSeries({1.5451e-10, 1.5806e-10, 1.5841e-10}, {40, 48, 56});
    const auto g = computeGridConvergence(rows);
    ASSERT_EQ(g.size(), 1u);
    EXPECT_GT(g[0].order, 10);
    EXPECT_TRUE(g[0].orderAboveScheme);
    EXPECT_NEAR(g[0].fineChange, (1.5841 - 1.5806) / 1.5841, 1e-9);
    ReportSettings settings;
    settings.title = "t";
    const std::string md = formatReportMarkdown(settings, rows, g, {});
    EXPECT_NE(md.find("no bound (order > 4)"), std::string::npos) << md;
    EXPECT_NE(md.find("The GCI is no error bound; the two finest grids differ by 0.221 %"), std::string::npos) << md;
    // A second-order series keeps its GCI.
    for (int i = 0; i < 3; ++i) rows[i].permeability = 2e-9 * (1 + 3.0 / (n[i] * n[i]));
    EXPECT_FALSE(computeGridConvergence(rows)[0].orderAboveScheme);
}

TEST_F(PermeabilityReport, AnOscillatorySeriesGetsNoOrderAndSaysWhy)
{
    // k falls then rises over three meshes (a made-up series shaped like snapped meshes of a
    // dense pack with layers: below the LBM at the coarsest, above it at the finest).
    const std::vector<ReportRow> rows = simpleFoamSeries({1.50e-10, 1.44e-10, 1.48e-10}, {32, 40, 56});
    const auto g = computeGridConvergence(rows);
    ASSERT_EQ(g.size(), 1u);
    EXPECT_TRUE(g[0].oscillatory);
    ReportSettings settings;
    settings.title = "t";
    const std::string md = formatReportMarkdown(settings, rows, g, {});
    EXPECT_NE(md.find("oscillatory: not in the asymptotic range"), std::string::npos) << md;
    EXPECT_NE(md.find("flips sign, so no order and no GCI"), std::string::npos) << md;
    EXPECT_NE(md.find("the two finest grids differ by 2.7"), std::string::npos) << md;
}

TEST_F(PermeabilityReport, ReportShowsMissingAndUnconvergedAndChecksFail)
{
    writeLbmRun(dir_ / "lbm-16", 16, 1.02e-9, true, 0.5);
    writeLbmRun(dir_ / "lbm-24", 24, 1.01e-9, true, 1.5);
    writeLbmRun(dir_ / "lbm-32", 32, 1.6e-9, false, 4.0);
    writeTextFile(dir_ / "system" / "reportDict",
                  "title \"unit test\";\nresults ( \"lbm-*/postProcessing/lbmPermeability/permeability.json\"\n"
                  "  \"foam-16/postProcessing/foamPermeability/permeability.json\" );\n"
                  "reference { type value; value 1e-9; source \"made up\"; }\nplots false;\n");
    ReportSettings s = readReportSettings(Dictionary::readFile(dir_ / "system" / "reportDict"), dir_);
    ASSERT_TRUE(s.reference);
    const auto rows = collectRows(s);
    ASSERT_EQ(rows.size(), 4u);
    EXPECT_TRUE(rows[3].missing);
    EXPECT_EQ(rows[3].name, "foam-16");
    EXPECT_FALSE(rows[2].usable());
    EXPECT_NEAR(*rows[0].relativeError(), 0.02, 1e-9);

    const Json j = writePermeabilityReport(s);
    const std::string md = readTextFile(s.outputDir / "report.md");
    EXPECT_NE(md.find("**missing**"), std::string::npos);
    EXPECT_NE(md.find("**not converged**"), std::string::npos);
    EXPECT_NE(md.find("+2 %"), std::string::npos) << md;
    EXPECT_EQ(j["cases"].size(), 4u);
    // The unconverged run is not in the k-against-resolution series of its method.
    const std::string data = readTextFile(s.outputDir / "k-vs-resolution.dat");
    const auto notConverged = data.find("# not converged");
    ASSERT_NE(notConverged, std::string::npos);
    EXPECT_EQ(data.substr(0, notConverged).find("32 "), std::string::npos) << data;

    s.requireAll = true;
    EXPECT_THROW(writePermeabilityReport(s), NumericalError);
    s.requireAll = false;
    s.maxError = 0.015;
    // maxError 1.5 % must fail on the +2 % run, and on it alone.
    const std::string tooFar = test::errorOf<NumericalError>([&] { writePermeabilityReport(s); });
    EXPECT_NE(tooFar.find("lbm-16"), std::string::npos) << tooFar;
    EXPECT_EQ(tooFar.find("lbm-24"), std::string::npos) << tooFar;
    EXPECT_TRUE(fs::is_regular_file(s.outputDir / "report.md"));
}

TEST_F(PermeabilityReport, AFileWithoutARequiredKeyIsARowThatNamesTheKey)
{
    // Every solver's file is read through core's record: a key left out (or misspelt) is no empty
    // column but an unreadable row that says which key, and the other rows are reported.
    writeLbmRun(dir_ / "lbm-16", 16, 1e-9, true, 0.5);
    Json j = foamRecord(1.1e-9, 16).toJson();
    j.erase("porosity");
    j["porositty"] = 0.784;
    writeJson(foamFile(dir_ / "foam-16"), j);
    writeTextFile(dir_ / "system" / "reportDict", "results ( \"*/postProcessing/*/permeability.json\" );\nplots false;\n");
    const ReportSettings s = readReportSettings(Dictionary::readFile(dir_ / "system" / "reportDict"), dir_);
    const auto rows = collectRows(s);
    ASSERT_EQ(rows.size(), 2u);
    EXPECT_TRUE(rows[0].missing);
    EXPECT_NE(rows[0].note.find("no 'porosity'"), std::string::npos) << rows[0].note;
    EXPECT_NE(rows[0].note.find(foamFile(dir_ / "foam-16").string()), std::string::npos) << rows[0].note;
    EXPECT_TRUE(rows[1].usable());
    EXPECT_EQ(rows[1].series, "lbm TRT");
    EXPECT_DOUBLE_EQ(*rows[1].resolution, 16);
    EXPECT_DOUBLE_EQ(*rows[1].steps, 1000);
}

TEST_F(PermeabilityReport, AnLbmFileWrittenBeforeTheMeasuresStillReads)
{
    // lbmPermeability's files from before `variant` and the measures' sentences: the same
    // resolution and steps, the series the method alone.
    Json j = lbmRecord(24, 1e-9, true, 2).toJson();
    for (const char* key : {"variant", "resolutionMeasure", "stepsMeasure"}) j.erase(key);
    writeJson(lbmFile(dir_ / "old"), j);
    writeTextFile(dir_ / "system" / "reportDict", "results ( \"old/postProcessing/lbmPermeability/permeability.json\" );\nplots false;\n");
    const auto rows = collectRows(readReportSettings(Dictionary::readFile(dir_ / "system" / "reportDict"), dir_));
    ASSERT_EQ(rows.size(), 1u);
    EXPECT_TRUE(rows[0].usable()) << rows[0].note;
    EXPECT_EQ(rows[0].series, "lbm");
    EXPECT_DOUBLE_EQ(*rows[0].resolution, 24);
    EXPECT_DOUBLE_EQ(*rows[0].steps, 1000);
}

TEST_F(PermeabilityReport, ATensorRunShowsItsTensorPrincipalValuesAndAnisotropy)
{
    writeLbmRun(dir_ / "scalar", 16, 1e-9, true, 0.5);
    PermeabilityRecord r = lbmRecord(16, 2e-9, true, 1.5);
    r.flowDirection = "all";
    PermeabilityTensor tensor;
    tensor.k = {{{3e-9, -1e-10, 0}, {-1e-10, 2e-9, 0}, {0, 0, 1e-9}}};
    tensor.principal = {3.01e-9, 1.99e-9, 1e-9};
    tensor.principalAxes = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
    tensor.anisotropy = 3.01;
    tensor.asymmetry = 1e-4;
    r.tensor = tensor;
    Json j = r.toJson();
    writeJson(lbmFile(dir_ / "tensor"), j);
    j["tensor"] = {{1, 2}, {3, 4}};
    writeJson(lbmFile(dir_ / "broken"), j);
    writeTextFile(dir_ / "system" / "reportDict",
                  "results ( \"scalar/postProcessing/lbmPermeability/permeability.json\"\n"
                  "  \"tensor/postProcessing/lbmPermeability/permeability.json\"\n"
                  "  \"broken/postProcessing/lbmPermeability/permeability.json\" );\nplots false;\n");
    const ReportSettings s = readReportSettings(Dictionary::readFile(dir_ / "system" / "reportDict"), dir_);
    const auto rows = collectRows(s);
    ASSERT_EQ(rows.size(), 3u);
    EXPECT_FALSE(rows[0].tensor);
    ASSERT_TRUE(rows[1].tensor);
    EXPECT_DOUBLE_EQ(rows[1].tensor->k[0][1], -1e-10);
    EXPECT_DOUBLE_EQ(*rows[1].tensor->anisotropy, 3.01);
    EXPECT_TRUE(rows[2].missing);
    EXPECT_NE(rows[2].note.find("3 rows of 3 numbers"), std::string::npos) << rows[2].note;
    const Json report = writePermeabilityReport(s);
    const std::string md = readTextFile(s.outputDir / "report.md");
    EXPECT_NE(md.find("## Permeability tensors"), std::string::npos) << md;
    EXPECT_NE(md.find("column j is the run driven along axis j"), std::string::npos) << md;
    EXPECT_NE(md.find("| x | 3e-09 | -1e-10 | 0 |"), std::string::npos) << md;
    EXPECT_NE(md.find("anisotropy 3.01"), std::string::npos) << md;
    EXPECT_NE(md.find("mean of the tensor's diagonal"), std::string::npos) << md;
    EXPECT_FALSE(report["cases"][0].contains("tensor"));
    EXPECT_DOUBLE_EQ(report["cases"][1]["tensor"][1][1].get<double>(), 2e-9);
    EXPECT_DOUBLE_EQ(report["cases"][1]["principal"][0].get<double>(), 3.01e-9);
}

TEST_F(PermeabilityReport, TheOpenFoamTensorIsShownBesideTheLbms)
{
    PermeabilityRecord lbm = lbmRecord(32, 2e-9, true, 1);
    lbm.flowDirection = "all";
    lbm.tensor = permeabilityTensor({{{2e-9, 0, 0}, {0, 2e-9, 0}, {0, 0, 1e-9}}}, 1e-3);
    writeJson(lbmFile(dir_ / "lbm"), lbm.toJson());
    PermeabilityRecord foam = foamRecord(2e-9, 20);
    foam.flowDirection = "all";
    foam.tensor = permeabilityTensor({{{2.04e-9, 1e-12, 0}, {0, 2.04e-9, 0}, {0, 0, 1.02e-9}}}, 1e-3);
    writeJson(foamFile(dir_ / "foam"), foam.toJson());
    writeTextFile(dir_ / "system" / "reportDict",
                  "results ( \"lbm/postProcessing/lbmPermeability/permeability.json\"\n"
                  "  \"foam/postProcessing/foamPermeability/permeability.json\" );\nplots false;\n");
    const ReportSettings s = readReportSettings(Dictionary::readFile(dir_ / "system" / "reportDict"), dir_);
    writePermeabilityReport(s);
    const std::string md = readTextFile(s.outputDir / "report.md");
    EXPECT_NE(md.find("### The tensors side by side"), std::string::npos) << md;
    // Each component against the first run's: +2 % on x.
    EXPECT_NE(md.find("| k_xx | 2e-09 | 2.04e-09 (+2 %) |"), std::string::npos) << md;
    EXPECT_NE(md.find("| k_xy | 0 | 1e-12 (+0.05 %) |"), std::string::npos) << md;
    // A diagonal entry against its own: k_zz +2 %, not +1 % of k_xx.
    EXPECT_NE(md.find("| k_zz | 1e-09 | 1.02e-09 (+2 %) |"), std::string::npos) << md;
}

TEST_F(PermeabilityReport, FormationFactorIsShownWhereARunHasOne)
{
    writeLbmRun(dir_ / "lbm-16", 16, 1.02e-9, true, 0.5);
    writeLbmRun(dir_ / "lbm-24", 24, 1.01e-9, true, 1.5);
    const fs::path withF = lbmFile(dir_ / "lbm-24");
    PermeabilityRecord r24 = PermeabilityRecord::read(withF);
    r24.formationFactor = RecordFormationFactor{3.2125, 2.5, 2.1, 30, true};
    writeJson(withF, r24.toJson());
    writeTextFile(dir_ / "system" / "reportDict",
                  "results ( \"lbm-*/postProcessing/lbmPermeability/permeability.json\" );\nplots false;\n");
    const ReportSettings s = readReportSettings(Dictionary::readFile(dir_ / "system" / "reportDict"), dir_);
    const auto rows = collectRows(s);
    ASSERT_EQ(rows.size(), 2u);
    EXPECT_FALSE(rows[0].formationFactor.has_value());
    EXPECT_DOUBLE_EQ(*rows[1].formationFactor, 3.2125);
    const Json j = writePermeabilityReport(s);
    const std::string md = readTextFile(s.outputDir / "report.md");
    EXPECT_NE(md.find("| porosity | F |"), std::string::npos) << md;
    EXPECT_NE(md.find("| 3.2125 |"), std::string::npos) << md;
    EXPECT_FALSE(j["cases"][0].contains("formationFactor"));
    EXPECT_DOUBLE_EQ(j["cases"][1]["formationFactor"].get<double>(), 3.2125);

    // Without a formation factor anywhere the table keeps its columns.
    r24.formationFactor.reset();
    writeJson(withF, r24.toJson());
    writePermeabilityReport(s);
    EXPECT_EQ(readTextFile(s.outputDir / "report.md").find("| F |"), std::string::npos);
}

TEST_F(PermeabilityReport, ShowsBothSolversConnectedPorosityWhereTheyCarryIt)
{
    writeLbmRun(dir_ / "lbm-16", 16, 1.0e-9, true, 0.5);
    const auto reportOn = [&] {
        writeTextFile(dir_ / "system" / "reportDict",
                      "results ( \"*/postProcessing/*/permeability.json\" );\nplots false;\n");
        const ReportSettings s = readReportSettings(Dictionary::readFile(dir_ / "system" / "reportDict"), dir_);
        const Json j = writePermeabilityReport(s);
        return std::pair{j, readTextFile(s.outputDir / "report.md")};
    };
    // Older results without it: no column.
    EXPECT_EQ(reportOn().second.find("connected porosity"), std::string::npos);
    const fs::path lbm = lbmFile(dir_ / "lbm-16");
    PermeabilityRecord l = PermeabilityRecord::read(lbm);
    l.clusters = RecordClusters{0.7612, 0.784 - 0.7612, 4, 1};
    writeJson(lbm, l.toJson());
    PermeabilityRecord f = foamRecord(1.05e-9, 16);
    f.clusters = RecordClusters{0.7598, 0.784 - 0.7598, 3, 1};
    writeJson(foamFile(dir_ / "foam-16"), f.toJson());
    const auto [j, md] = reportOn();
    EXPECT_NE(md.find("| porosity | connected porosity |"), std::string::npos) << md;
    EXPECT_NE(md.find("| 0.7612 |"), std::string::npos) << md;
    EXPECT_NE(md.find("| 0.7598 |"), std::string::npos) << md;
    ASSERT_EQ(j["cases"].size(), 2u);
    for (const Json& c : j["cases"]) EXPECT_TRUE(c.contains("connectedPorosity")) << c.dump();
}

TEST_F(PermeabilityReport, BadReportDictNamesTheKey)
{
    const std::string noResults =
        test::errorOf<InputError>([&] { readReportSettings(Dictionary::parse("title x;", "reportDict"), dir_); });
    EXPECT_NE(noResults.find("results"), std::string::npos) << noResults;
    EXPECT_THROW(readReportSettings(Dictionary::parse("results ( 3 );", "reportDict"), dir_), InputError);
    EXPECT_THROW(readReportSettings(Dictionary::parse("results ( (\"a\" -1) );", "reportDict"), dir_), InputError);
    EXPECT_THROW(readReportSettings(Dictionary::parse("results ( \"a\" ); reference { type magic; }", "reportDict"), dir_),
                 InputError);
}

TEST_F(PermeabilityReport, APackingThatCannotGiveTheReferenceIsRefusedAtTheTypeEntry)
{
    // The check runs on the packing after reading, and still names reportDict's line.
    writePackingCsv(dir_ / "constant" / "packing.csv", simpleCubic(0.2, false));
    const std::string e = test::errorOf<InputError>([&] {
        readReportSettings(Dictionary::parse("results ( \"a\" );\nreference\n{\n    type zickHomsy;\n}\n", "reportDict"), dir_);
    });
    EXPECT_NE(e.find("reportDict:4: "), std::string::npos) << e;
    EXPECT_NE(e.find("zickHomsy needs one sphere in a periodic cube"), std::string::npos) << e;
}

TEST_F(PermeabilityReport, GnuplotMakesBothPictures)
{
    if (std::system("command -v gnuplot > /dev/null 2>&1") != 0) GTEST_SKIP() << "gnuplot is not on PATH (apt-get install -y gnuplot)";
    std::vector<ReportRow> rows;
    for (int n : {16, 24, 32}) {
        for (const char* series : {"lbm TRT", "openfoam-simpleFoam"}) {
            ReportRow r;
            r.name = series + std::to_string(n);
            r.series = series;
            r.converged = true;
            r.resolution = n;
            r.wallTime = n * 0.1;
            r.permeability = 1e-9 * (1 + 1.0 / n);
            r.reference = ReferenceValue{1e-9, "test"};
            rows.push_back(r);
        }
    }
    const auto made = writePlots(dir_, rows, ReferenceValue{1e-9, "test"}, true);
    ASSERT_EQ(made.size(), 2u);
    for (const std::string& png : made) {
        std::ifstream in(dir_ / png, std::ios::binary);
        char magic[4] = {};
        in.read(magic, 4);
        EXPECT_EQ(std::string(magic + 1, 3), "PNG") << png;
    }
}

namespace {

/// An LBM run along z with a small fields.vti (a solid column in a uniform flow) beside it.
void writeLbmRunWithFields(const fs::path& caseDir, int resolution, double k, bool converged)
{
    writeLbmRun(caseDir, resolution, k, converged, 1.0); // along z
    constexpr int n = 6;
    std::vector<float> velocity(3 * n * n * n, 0.0f);
    std::vector<std::uint8_t> solid(n * n * n, 0);
    for (int c = 0; c < n * n * n; ++c) {
        const int i = c % n, jj = (c / n) % n;
        solid[c] = (i == 2 || i == 3) && (jj == 2 || jj == 3);
        if (!solid[c]) velocity[3 * c + 2] = float(1 + i);
    }
    writeVti(caseDir / "postProcessing" / "lbmPermeability" / "fields.vti", {n, n, n}, {1e-4, 1e-4, 1e-4}, {0, 0, 0},
             {{"velocityOverDarcyVelocity", 3, velocity}, {"solid", 1, solid}});
}

ReportSettings pictureReport(const fs::path& dir)
{
    writePackingCsv(dir / "constant" / "packing.csv", simpleCubic(0.2, true));
    writeTextFile(dir / "system" / "reportDict",
                  "results ( \"lbm-*/postProcessing/lbmPermeability/permeability.json\" );\nplots false;\n");
    return readReportSettings(Dictionary::readFile(dir / "system" / "reportDict"), dir);
}

} // namespace

TEST_F(PermeabilityReportPictures, MissingRendererIsALineAndTheRestIsWritten)
{
    writeLbmRunWithFields(dir_ / "lbm-16", 16, 1e-9, true);
    ReportSettings s = pictureReport(dir_);
    s.renderer.program = (dir_ / "nowhere" / "renderPictures").string();
    const Json j = writePermeabilityReport(s);
    const std::string md = readTextFile(s.outputDir / "report.md");
    EXPECT_NE(md.find("## Pictures"), std::string::npos) << md;
    EXPECT_NE(md.find("No packing picture: renderPictures is not an executable at"), std::string::npos) << md;
    EXPECT_NE(md.find("No velocity picture: renderPictures is not an executable at"), std::string::npos) << md;
    EXPECT_NE(md.find("| lbm-16 | lbm TRT |"), std::string::npos) << md; // the table is there
    ASSERT_EQ(j["pictures"].size(), 2u);
    for (const Json& p : j["pictures"]) EXPECT_TRUE(p.contains("reason")) << p.dump();
    EXPECT_FALSE(fs::exists(s.outputDir / "packing.png"));
}

TEST_F(PermeabilityReportPictures, AParallelRunsFieldsPvtiIsTheOneDrawn)
{
    writeLbmRunWithFields(dir_ / "lbm-16", 16, 1e-9, true);
    const fs::path post = dir_ / "lbm-16" / "postProcessing" / "lbmPermeability";
    // What a later parallel run leaves beside an earlier serial one (which it would remove).
    writePvti(post / "fields.pvti", {6, 6, 6}, {1e-4, 1e-4, 1e-4}, {0, 0, 0}, {{"solid", 1, std::vector<std::uint8_t>{}}},
              {{{0, 0, 0}, {6, 6, 6}, "fields/fields_0.vti"}});
    fs::last_write_time(post / "fields.pvti", fs::last_write_time(post / "fields.vti") + std::chrono::seconds(1));
    ReportSettings s = pictureReport(dir_);
    s.renderer.program = (dir_ / "nowhere" / "renderPictures").string();
    const Json j = writePermeabilityReport(s);
    ASSERT_EQ(j["pictures"].size(), 2u);
    EXPECT_NE(j["pictures"][1]["caption"].get<std::string>().find("(fields.pvti, flow along z)"), std::string::npos)
        << j["pictures"][1].dump();
    fs::remove(post / "fields.vti");
    EXPECT_NE(writePermeabilityReport(s)["pictures"][1]["caption"].get<std::string>().find("fields.pvti"), std::string::npos);
}

TEST_F(PermeabilityReportPictures, AnLbmRunWithoutFieldsSaysSoAndPicturesFalseDrawsNothing)
{
    writeLbmRun(dir_ / "lbm-16", 16, 1e-9, true, 1.0);
    ReportSettings s = pictureReport(dir_);
    s.renderer.program = (dir_ / "nowhere" / "renderPictures").string();
    writePermeabilityReport(s);
    EXPECT_NE(readTextFile(s.outputDir / "report.md").find("No velocity picture: no LBM run wrote its fields (lbmDict writeFields true"),
              std::string::npos);
    s.pictures = false;
    const Json j = writePermeabilityReport(s);
    EXPECT_EQ(readTextFile(s.outputDir / "report.md").find("## Pictures"), std::string::npos);
    EXPECT_TRUE(j["pictures"].empty());
}

TEST_F(PermeabilityReportPictures, DrawsThePackingAndTheFinestUsableRunsVelocity)
{
    if (const std::string why = test::noDisplayReason(); !why.empty()) GTEST_SKIP() << why;
    writeLbmRunWithFields(dir_ / "lbm-16", 16, 1.02e-9, true);
    writeLbmRunWithFields(dir_ / "lbm-24", 24, 1.01e-9, true);
    writeLbmRunWithFields(dir_ / "lbm-32", 32, 1.5e-9, false); // finer, but not converged
    ReportSettings s = pictureReport(dir_);
    s.renderer = test::testRenderer(240, 180);
    const Json j = writePermeabilityReport(s);
    const std::string md = readTextFile(s.outputDir / "report.md");
    EXPECT_NE(md.find("](packing.png)"), std::string::npos) << md;
    EXPECT_NE(md.find("](velocity.png)"), std::string::npos) << md;
    EXPECT_NE(md.find("middle plane of lbm-24 (fields.vti, flow along z)"), std::string::npos) << md;
    for (const char* png : {"packing.png", "velocity.png"}) {
        std::ifstream in(s.outputDir / png, std::ios::binary);
        char magic[4] = {};
        in.read(magic, 4);
        EXPECT_EQ(std::string(magic + 1, 3), "PNG") << png;
    }
    ASSERT_EQ(j["pictures"].size(), 2u);
    EXPECT_EQ(j["pictures"][1]["file"], "velocity.png");
}

TEST_F(PermeabilityReport, AFlowCurveIsTabledAgainstTheCorrelationsAndPlotted)
{
    PermeabilityRecord r = foamRecord(1e-9, 32);
    r.flowCurve = Json{{"reynolds", {0.01, 1.0, 10.0}},
                      {"superficialVelocity", {1e-5, 1e-3, 1e-2}},
                      {"pressureGradient", {10.0, 1010.0, 11000.0}},
                      {"ergunPressureGradient", {8.0, 808.0, 9000.0}},
                      {"eisfeldSchnitzleinPressureGradient", {10.0, 1000.0, 10000.0}},
                      {"converged", {true, true, false}},
                      {"forchheimer", {{"permeability", 1.001e-9}, {"beta", 1.2e4}, {"permeabilityDeviation", 0.001}}}};
    Json j = r.toJson();
    writeJson(foamFile(dir_ / "bed"), j);
    writeTextFile(dir_ / "system" / "reportDict",
                  "results ( \"bed/postProcessing/foamPermeability/permeability.json\" );\nplots false;\npictures false;\n");
    const ReportSettings s = readReportSettings(Dictionary::readFile(dir_ / "system" / "reportDict"), dir_);
    writePermeabilityReport(s);
    const std::string md = readTextFile(s.outputDir / "report.md");
    EXPECT_NE(md.find("## Flow curves"), std::string::npos) << md;
    // 1010 against Ergun's 808 and the wall-corrected 1000.
    EXPECT_NE(md.find("| 1 | 0.001 | 1010 | +25 % | +1 % | yes |"), std::string::npos) << md;
    EXPECT_NE(md.find("| **no** |"), std::string::npos) << md;
    EXPECT_NE(md.find("k = 1.001e-09 m² (+0.1 % from the creeping run), β = 1.2e+04 1/m"), std::string::npos) << md;
    // The plot's data holds the converged points only.
    const std::string data = readTextFile(s.outputDir / "flow-curve.dat");
    EXPECT_NE(data.find("1 1010 808 1000"), std::string::npos) << data;
    EXPECT_EQ(data.find("11000"), std::string::npos) << data;
    EXPECT_TRUE(fs::is_regular_file(s.outputDir / "flow-curve.gp"));

    // A flow curve whose lists differ in length is refused naming the file.
    j["flowCurve"]["converged"] = {true};
    writeJson(dir_ / "bed" / "postProcessing" / "foamPermeability" / "permeability.json", j);
    EXPECT_THROW(writePermeabilityReport(s), IoError);
}

TEST_F(PermeabilityReport, DrainageRunsAreTabledApartFromThePermeabilities)
{
    Json d;
    d["method"] = "image";
    d["capillaryPressure"] = {100.0, 200.0, 400.0};
    d["wettingSaturation"] = {1.0, 0.6, 0.2};
    d["entryPressure"] = 200.0;
    d["breakthroughPressure"] = nullptr;
    d["residualWettingSaturation"] = 0.2;
    d["krWetting"] = {1.0, 0.3, 0.01};
    d["plot"] = {{"made", true}, {"file", "pc-saturation.png"}};
    const fs::path out = dir_ / "dry" / "postProcessing" / "drainage";
    writeJson(out / "drainage.json", d);
    writeTextFile(out / "pc-saturation.png", "not really a png");
    writeLbmRun(dir_ / "lbm-32", 32, 1e-9, true, 1.0);
    writeTextFile(dir_ / "system" / "reportDict",
                  "results ( \"lbm-32/postProcessing/lbmPermeability/permeability.json\"\n"
                  "  \"dry/postProcessing/drainage/drainage.json\" );\nplots false;\npictures false;\nrequireAll true;\n");
    const ReportSettings s = readReportSettings(Dictionary::readFile(dir_ / "system" / "reportDict"), dir_);
    const Json report = writePermeabilityReport(s); // requireAll: the drainage run is no unusable permeability row
    EXPECT_EQ(report.at("cases").size(), 1u);
    ASSERT_EQ(report.at("drainage").size(), 1u);
    EXPECT_EQ(report.at("drainage")[0].at("entryPressure").get<double>(), 200.0);
    EXPECT_TRUE(report.at("drainage")[0].at("breakthroughPressure").is_null());
    const std::string md = readTextFile(s.outputDir / "report.md");
    EXPECT_NE(md.find("## Drainage"), std::string::npos) << md;
    EXPECT_NE(md.find("| dry | image | 3 | 200 | none in the range | 0.2 | yes |"), std::string::npos) << md;
    EXPECT_NE(md.find("(drainage-dry-pc-saturation.png)"), std::string::npos) << md;
    EXPECT_TRUE(fs::is_regular_file(s.outputDir / "drainage-dry-pc-saturation.png"));

    // A drainage.json without its curve is refused naming the file.
    d.erase("wettingSaturation");
    writeJson(out / "drainage.json", d);
    EXPECT_THROW(writePermeabilityReport(s), IoError);
}

namespace {

/// k(h) = k0 (1 + c h²), h = 1/n: a second-order series with the known limit k0.
double secondOrder(double k0, double c, int n) { return k0 * (1 + c / (double(n) * n)); }

/// A random pack's report: LBM TRT at 24, 32, 48 on k0 (1 + 40 h²), one simpleFoam run 3 % above k0,
/// Kozeny–Carman 23 % below k0 as the report's reference (a correlation).
ReportSettings randomPackReport(const fs::path& dir, double k0, bool plots)
{
    for (int n : {24, 32, 48}) writeLbmRun(dir / ("lbm-" + std::to_string(n)), n, secondOrder(k0, 40, n), true, n * 0.05);
    writeJson(foamFile(dir / "foam-24"), foamRecord(1.03 * k0, 24).toJson());
    writeTextFile(dir / "system" / "reportDict",
                  std::string("results ( \"lbm-*/postProcessing/lbmPermeability/permeability.json\"\n"
                              "  \"foam-*/postProcessing/foamPermeability/permeability.json\" );\npictures false;\nplots ") +
                      (plots ? "true" : "false") + ";\n");
    ReportSettings s = readReportSettings(Dictionary::readFile(dir / "system" / "reportDict"), dir);
    s.reference = ReferenceValue{0.77 * k0, "Kozeny–Carman (a correlation)", true};
    return s;
}

} // namespace

TEST_F(PermeabilityReportErrorReference, WithoutAnExactAnswerErrorsAreAgainstTheExtrapolatedK)
{
    const double k0 = 2.8e-9;
    const ReportSettings s = randomPackReport(dir_, k0, false);
    auto rows = collectRows(s);
    for (ReportRow& r : rows) r.reference = s.reference;
    const auto g = computeGridConvergence(rows);
    const auto ext = extrapolatedReference(g);
    ASSERT_TRUE(ext);
    EXPECT_EQ(ext->series, "lbm TRT");
    EXPECT_NEAR(ext->permeability / k0, 1, 1e-9);
    // The band: the fine-grid GCI (1.25 times the fine run's error over its k) times the fine k.
    const double kFine = secondOrder(k0, 40, 48);
    EXPECT_NEAR(ext->gci, 1.25 * (kFine - k0) / kFine, 1e-9);
    EXPECT_NEAR(ext->band, 1.25 * (kFine - k0), 1e-9 * k0);
    EXPECT_NEAR(ext->relativeBand(), 1.25 * (kFine - k0) / k0, 1e-9);
    for (const ReportRow& r : rows) {
        const auto err = runError(r, ext);
        ASSERT_TRUE(err) << r.name;
        const double expected = r.series == "lbm TRT" ? 40 / (*r.resolution * *r.resolution) : 0.03;
        EXPECT_NEAR(*err, expected, 1e-8) << r.name;
        // The correlation's distance stays what it was.
        EXPECT_NEAR(*r.relativeError(), *r.permeability / (0.77 * k0) - 1, 1e-12) << r.name;
    }

    const Json j = writePermeabilityReport(s);
    EXPECT_EQ(j["errorReference"]["type"], "extrapolated");
    EXPECT_EQ(j["errorReference"]["series"], "lbm TRT");
    EXPECT_NEAR(j["errorReference"]["permeability"].get<double>() / k0, 1, 1e-9);
    for (const Json& c : j["cases"]) {
        ASSERT_TRUE(c.contains("error")) << c.dump();
        EXPECT_EQ(c["errorAgainst"], "extrapolated");
    }
    const std::string md = readTextFile(s.outputDir / "report.md");
    EXPECT_NE(md.find("measure each run against the Richardson-extrapolated k of lbm TRT (resolutions 48, 32, 24)"),
              std::string::npos) << md;
    EXPECT_NE(md.find("| error | vs correlation | converged |"), std::string::npos) << md;
    // simpleFoam +3 % from k_ext in "error", +33.8 % from Kozeny–Carman in "vs correlation".
    EXPECT_NE(md.find("| +3 % | +33.8 % |"), std::string::npos) << md;
    // speed-vs-error.dat: the error of lbm-24 against k_ext, and the band's edge after the runs.
    const std::string data = readTextFile(s.outputDir / "speed-vs-error.dat");
    EXPECT_NE(data.find("1.2 " + formatNumber(40.0 / 576, 8)), std::string::npos) << data;
    EXPECT_NE(data.find("# the extrapolated reference's band\n1.2 " + formatNumber(ext->relativeBand(), 8)), std::string::npos)
        << data;
}

TEST_F(PermeabilityReportErrorReference, TheCredibleSeriesWithTheSmallestGciIsTheReference)
{
    // A coarse second-order series, a finer one (smaller GCI), and an oscillatory one with the
    // smallest change of all, which gives no bound and must not be chosen.
    std::vector<ReportRow> rows;
    const auto add = [&](const std::string& series, int n, double k) {
        ReportRow r;
        r.name = series + std::to_string(n);
        r.series = series;
        r.converged = true;
        r.resolution = n;
        r.permeability = k;
        rows.push_back(r);
    };
    for (int n : {16, 24, 32}) add("coarse", n, secondOrder(1e-9, 30, n));
    for (int n : {48, 64, 96}) add("fine", n, secondOrder(1.01e-9, 30, n));
    add("oscillating", 40, 1.0000e-9);
    add("oscillating", 48, 0.9999e-9);
    add("oscillating", 56, 1.00005e-9);
    const auto g = computeGridConvergence(rows);
    ASSERT_EQ(g.size(), 3u);
    ASSERT_TRUE(g[2].oscillatory);
    const auto ext = extrapolatedReference(g);
    ASSERT_TRUE(ext);
    EXPECT_EQ(ext->series, "fine");
    EXPECT_NEAR(ext->permeability / 1.01e-9, 1, 1e-9);
    EXPECT_DOUBLE_EQ(ext->resolutions[0], 96);
    // A row with an exact answer keeps it: its error is against that, not k_ext.
    ReportRow exact = rows[0];
    exact.reference = ReferenceValue{1e-9, "exact"};
    EXPECT_NEAR(*runError(exact, ext), 30.0 / 256, 1e-9);
    // Nothing credible: no reference.
    EXPECT_FALSE(extrapolatedReference({g[2]}));
}

TEST_F(PermeabilityReportErrorReference, FewerThanThreeResolutionsGiveNoErrorAndSaySo)
{
    // The quickstart's layout: LBM at two resolutions, simpleFoam at one, Kozeny–Carman.
    const double k0 = 2.8e-9;
    ReportSettings s = randomPackReport(dir_, k0, true);
    fs::remove_all(dir_ / "lbm-24");
    // An earlier report's speed plot must not stay beside this one.
    fs::create_directories(s.outputDir);
    writeTextFile(s.outputDir / "speed-vs-error.png", "old");
    const Json j = writePermeabilityReport(s);
    EXPECT_EQ(j["errorReference"]["type"], "none");
    for (const Json& c : j["cases"]) {
        EXPECT_FALSE(c.contains("error")) << c.dump();
        EXPECT_TRUE(c.contains("relativeError")) << c.dump(); // the correlation's distance
    }
    const std::string md = readTextFile(s.outputDir / "report.md");
    EXPECT_NE(md.find("Error reference: none. No exact answer is given and no series has three usable resolutions"),
              std::string::npos) << md;
    EXPECT_NE(md.find("| vs correlation | converged |"), std::string::npos) << md;
    EXPECT_EQ(md.find("| error |"), std::string::npos) << "no column of blanks: " << md;
    EXPECT_NE(md.find("| +33.8 % | yes |"), std::string::npos) << md;
    EXPECT_FALSE(fs::exists(s.outputDir / "speed-vs-error.png"));
    EXPECT_FALSE(fs::exists(s.outputDir / "speed-vs-error.gp"));
    EXPECT_FALSE(fs::exists(s.outputDir / "speed-vs-error.dat")) << "no data for a plot that is not drawn";
    EXPECT_EQ(md.find("speed-vs-error.png"), std::string::npos) << md;
    EXPECT_TRUE(fs::exists(s.outputDir / "k-vs-resolution.gp"));
    EXPECT_EQ(readTextFile(s.outputDir / "k-vs-resolution.gp").find("title 'reference'"), std::string::npos)
        << "a correlation is no reference line";
}

TEST_F(PermeabilityReportErrorReference, GnuplotDrawsTheBandOfTheExtrapolatedReference)
{
    if (std::system("command -v gnuplot > /dev/null 2>&1") != 0) GTEST_SKIP() << "gnuplot is not on PATH (apt-get install -y gnuplot)";
    const ReportSettings s = randomPackReport(dir_, 2.8e-9, true);
    const Json j = writePermeabilityReport(s);
    ASSERT_EQ(j["plots"].size(), 2u) << j["plots"].dump();
    const std::string speed = readTextFile(s.outputDir / "speed-vs-error.gp");
    EXPECT_NE(speed.find("Richardson-extrapolated k of lbm TRT"), std::string::npos) << speed;
    EXPECT_NE(speed.find("set object 1 rectangle"), std::string::npos) << speed;
    EXPECT_NE(speed.find("GCI band of k_{ext}"), std::string::npos) << speed;
    EXPECT_NE(readTextFile(s.outputDir / "k-vs-resolution.gp").find("filledcurves"), std::string::npos);
    for (const char* png : {"speed-vs-error.png", "k-vs-resolution.png"}) {
        std::ifstream in(s.outputDir / png, std::ios::binary);
        char magic[4] = {};
        in.read(magic, 4);
        EXPECT_EQ(std::string(magic + 1, 3), "PNG") << png;
    }
}

TEST_F(PermeabilityReport, EachRunsSlowestStageIsShownAndKeptInReportJson)
{
    PermeabilityRecord lbm = lbmRecord(24, 1e-9, true, 3);
    lbm.stages = {{"solid", 0.5}, {"lattice", 0.2}, {"solve", 2.0}, {"writing fields", 0.3}};
    writeJson(lbmFile(dir_ / "lbm-24"), lbm.toJson());
    PermeabilityRecord foam = foamRecord(1.02e-9, 24);
    foam.stages = {{"blockMesh", 1.0}, {"snappyHexMesh", 9.0}, {"simpleFoam", 6.0}};
    writeJson(foamFile(dir_ / "foam-24"), foam.toJson());
    writeLbmRun(dir_ / "old", 16, 1e-9, true, 1); // a record without stages
    writeTextFile(dir_ / "system" / "reportDict",
                  "results ( \"*/postProcessing/*/permeability.json\" );\nplots false;\npictures false;\n");
    const ReportSettings s = readReportSettings(Dictionary::readFile(dir_ / "system" / "reportDict"), dir_);
    const auto rows = collectRows(s);
    ASSERT_EQ(rows.size(), 3u);
    const Json j = writePermeabilityReport(s);
    const std::string md = readTextFile(s.outputDir / "report.md");
    EXPECT_NE(md.find("## Stages"), std::string::npos) << md;
    EXPECT_NE(md.find("| lbm-24 | lbm TRT | solve | 2 | 66.7 % | solid 0.5, lattice 0.2, solve 2, writing fields 0.3 |"),
              std::string::npos) << md;
    EXPECT_NE(md.find("| foam-24 | openfoam-simpleFoam | snappyHexMesh | 9 | 56.2 % |"), std::string::npos) << md;
    EXPECT_EQ(md.find("| old |", md.find("## Stages")), std::string::npos) << "a run without stages has no line";
    for (const Json& c : j["cases"]) {
        if (c["case"] == "foam-24") {
            EXPECT_EQ(c["slowestStage"]["stage"], "snappyHexMesh");
            EXPECT_EQ(c["stages"].size(), 3u);
        }
        if (c["case"] == "old") {
            EXPECT_FALSE(c.contains("stages"));
        }
    }
}
