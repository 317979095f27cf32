// The whole sponge in a game loop against a stand-in engine: conservation of every fluid over a
// long seeded run with latency, kill zones and a full engine; the per-frame CSV
// (engine/interact/player.cpp, csv.cpp; docs/player.md).
#include <catch2/catch.hpp>

#include <locale>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "support/interact_world.hpp"
#include "slosh/player.hpp"

using namespace slosh;

namespace {

constexpr double kDt = 1.0 / 60.0;
constexpr double kS = 0.02;
constexpr double kCell = 0.05;

FluidSetup both_systems() {
    FluidSetup f;
    f.spacing = kS;
    f.lattice_mass = {0.4, 0.9};
    f.dye_layers = 2;
    f.cell_size = kCell;
    return f;
}

Level level() {
    Level l;
    l.domain = {2.0, 1.0};
    Obstacle bump;
    bump.shape = Obstacle::Shape::Circle;
    bump.center = {1.6f, -0.2f};
    bump.radius = 0.25f;
    l.solids.push_back(bump);
    l.spouts.push_back({{{1.85, 0.0}, {2.0, 0.3}}, {FluidSystem::Particles, 1}});
    l.spouts.push_back({{{0.0, 0.0}, {0.12, 0.3}}, {FluidSystem::Grid, 1}});
    return l;
}

// A pool of two fluids, a dye grid, a kill zone, a sponge with seeded random inputs; reports
// the fluid accounts every frame.
struct Run {
    int export_lag, answer_lag;
    std::uint32_t seed;
    int frames = 2000;
    std::vector<PlayerRecord> records;
    int rejected_edits = 0, refused_additions = 0;

    struct Account {
        double start = 0.0, now = 0.0;
    };

    template <class Check>
    void go(const Check& check_accounts) {
        test::FakeEngine engine(export_lag, answer_lag, {2.0, 1.0});
        for (double y = 0.5 * kS; y < 0.16; y += kS)
            for (double x = 0.3 + 0.5 * kS; x < 1.4; x += kS)
                engine.add({{x, y}, {0.0, 0.0}, x < 0.85 ? 0.4f : 0.9f, x < 0.85 ? 0u : 1u});
        engine.make_grid(2, 40, 20, kCell);
        std::mt19937 rng(seed);
        std::uniform_real_distribution<double> u(0.0, 1.0);
        for (auto& layer : engine.dye())
            for (double& c : layer) c = 0.02 * u(rng);
        engine.capacity = engine.particles().size() - 4;   // releases refused until the sponge has removed some
        engine.start();
        PlayerConfig config;
        config.start = {0.5, 0.3};
        Player player(config, level(), both_systems());
        const auto accounts = [&] {
            std::vector<double> a;
            for (std::uint32_t f = 0; f < 2; ++f)
                a.push_back(engine.world_mass(f) + engine.killed(f) + player.held({FluidSystem::Particles, int(f)}) -
                            player.spout_total({FluidSystem::Particles, int(f)}));
            for (int l = 0; l < 2; ++l)
                a.push_back(engine.world_dye(l) + player.held({FluidSystem::Grid, l}) - player.spout_total({FluidSystem::Grid, l}));
            return a;
        };
        const std::vector<double> start = accounts();
        PlayerInputs in;
        for (int i = 0; i < frames; ++i) {
            if (i % 20 == 0) {   // new random inputs every third of a second
                in.move = std::round(2.0 * u(rng) - 1.0);
                const double what = u(rng);
                in.absorb = what < 0.5;
                in.release = what > 0.75;
                in.crouch = u(rng) < 0.1;
            }
            in.jump = u(rng) < 0.03;
            const PlayerImports im = player.step(in, kDt, engine.latest());
            // A kill zone that now and then takes a particle the sponge is editing.
            const bool strike = !im.edits.empty() && u(rng) < 0.2;
            const std::uint32_t victim = strike ? im.edits[std::size_t(u(rng) * double(im.edits.size()))].id : 0;
            engine.submit(im);
            engine.advance(player, kDt, [&](test::FakeEngine& e) {
                if (strike && e.particles().count(victim)) e.kill(victim);
            });
            records.push_back(player.last_record());
            check_accounts(i, start, accounts(), player);
        }
        engine.flush(player);
        check_accounts(frames, start, accounts(), player);
        rejected_edits = engine.rejected_edits;
        refused_additions = engine.refused_additions;
    }
};

}  // namespace

TEST_CASE("interact/conservation: world + held (+ killed - spout) per fluid over 2000 frames, to 1e-12", "[interact]") {
    for (int answer_lag : {0, 2}) {
        Run run{2, answer_lag, 20240607};
        double absorbed = 0.0, released = 0.0, refunded = 0.0, dye_in = 0.0, dye_out = 0.0;
        run.go([&](int frame, const std::vector<double>& start, const std::vector<double>& now, const Player& p) {
            REQUIRE(p.held_mass() <= p.config().capacity * (1.0 + 1e-12));
            if (answer_lag > 0 && frame < run.frames) return;   // answers in flight: settled at the end
            for (std::size_t k = 0; k < start.size(); ++k) {
                INFO("answer lag " << answer_lag << ", frame " << frame << ", account " << k);
                REQUIRE(now[k] == Approx(start[k]).epsilon(1e-12));
            }
        });
        for (const PlayerRecord& r : run.records) {
            absorbed += r.absorbed_particles;
            released += r.released_particles;
            refunded += r.refunded_particles;
            dye_in += r.absorbed_dye;
            dye_out += r.released_dye;
        }
        // The run exercised every path.
        INFO("absorbed " << absorbed << ", released " << released << ", refunded " << refunded << ", dye " << dye_in
                         << " in, " << dye_out << " out; " << run.rejected_edits << " edits rejected, "
                         << run.refused_additions << " additions refused");
        CHECK(absorbed > 5.0);
        CHECK(released > 1.0);
        CHECK(refunded > 0.0);
        CHECK(run.rejected_edits > 10);
        CHECK(run.refused_additions > 0);
        CHECK(dye_in > 0.0);
        CHECK(dye_out > 0.0);
    }
}

TEST_CASE("interact/record: one per frame with the step's time, body and amounts", "[interact]") {
    Run run{0, 0, 5};
    run.frames = 300;
    run.go([](int, const std::vector<double>&, const std::vector<double>&, const Player&) {});
    REQUIRE(run.records.size() == 300);
    for (std::size_t i = 0; i < run.records.size(); ++i) {
        const PlayerRecord& r = run.records[i];
        REQUIRE(r.frame == i);
        REQUIRE(r.time == Approx(double(i + 1) * kDt).epsilon(1e-12));
        REQUIRE(r.held_particles.size() == 2);
        REQUIRE(r.held_dye.size() == 2);
        REQUIRE(r.fullness >= 0.0);
        REQUIRE(r.fullness <= 1.0);
        REQUIRE(r.mass >= 1.0);
        REQUIRE(r.wetness == Approx(r.fullness));   // the default wetness curve is the identity
    }
}

TEST_CASE("interact/csv: header, one row per frame, byte-identical on a repeated run whatever the stream's locale",
          "[interact]") {
    Run first{2, 1, 99};
    first.frames = 600;
    first.go([](int, const std::vector<double>&, const std::vector<double>&, const Player&) {});
    std::ostringstream a;
    write_player_csv(a, 2, 2, first.records);

    // The same run again, written through a stream whose locale has a decimal comma and
    // thousands grouping: the CSV does not go through the stream's number formatting.
    struct Comma : std::numpunct<char> {
        char do_decimal_point() const override { return ','; }
        char do_thousands_sep() const override { return '.'; }
        std::string do_grouping() const override { return "\3"; }
    };
    Run second{2, 1, 99};
    second.frames = 600;
    second.go([](int, const std::vector<double>&, const std::vector<double>&, const Player&) {});
    std::ostringstream b;
    b.imbue(std::locale(std::locale::classic(), new Comma));
    write_player_csv(b, 2, 2, second.records);
    CHECK(a.str() == b.str());

    const std::string csv = a.str();
    CHECK(csv.rfind("frame,time,x,y,vx,vy,grounded,crouching,held_p0,held_p1,held_d0,held_d1,fullness,mass,wetness,"
                    "absorbed_particles,released_particles,refunded_particles,absorbed_dye,released_dye,spout\n",
                    0) == 0);
    CHECK(std::count(csv.begin(), csv.end(), '\n') == 601);
    // Every row has the header's 21 columns and its numbers read back exactly.
    std::istringstream lines(csv);
    std::string line;
    std::getline(lines, line);
    std::size_t row = 0;
    while (std::getline(lines, line)) {
        REQUIRE(std::count(line.begin(), line.end(), ',') == 20);
        const PlayerRecord& r = first.records[row++];
        std::istringstream cells(line);
        std::string cell;
        std::getline(cells, cell, ',');
        REQUIRE(cell == std::to_string(r.frame));
        std::getline(cells, cell, ',');
        REQUIRE(std::stod(cell) == r.time);
        std::getline(cells, cell, ',');
        REQUIRE(std::stod(cell) == r.position.x);
    }
    // Mismatched columns are refused rather than written.
    std::ostringstream c;
    CHECK_THROWS_AS(write_player_csv(c, 3, 2, first.records), std::invalid_argument);
    CHECK(c.str().empty());
}

TEST_CASE("interact/player: a bad config or step is refused with the reason", "[interact]") {
    PlayerConfig config;
    config.capacity = 0.0;
    CHECK_THROWS_WITH(Player(config, level(), both_systems()),
                      "player.capacity: 0 is out of range; allowed: a number in (0, 1000000000]");
    Player player(PlayerConfig{}, level(), both_systems());
    CHECK_THROWS_AS(player.step({}, 0.0, {}), std::invalid_argument);
    CHECK_THROWS_AS(player.step({}, 2.0, {}), std::invalid_argument);
    PlayerInputs nan;
    nan.move = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_AS(player.step(nan, kDt, {}), std::invalid_argument);
    PlayerInputs absorb;
    absorb.absorb = true;
    const std::vector<ParticleRow> foreign{{1, {0.25f, 0.05f}, {0.0f, 0.0f}, 0.4f, 5}};
    CHECK_THROWS_AS(player.step(absorb, kDt, {0, foreign}), std::invalid_argument);
}
