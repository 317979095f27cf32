// The per-frame CSV beside the frames (docs/player.md "Record").
#include <ostream>
#include <stdexcept>

#include "interact/format.hpp"
#include "slosh/player.hpp"

namespace slosh {

std::string player_csv_header(int particle_fluids, int dye_layers) {
    std::string h = "frame,time,x,y,vx,vy,grounded,crouching";
    for (int f = 0; f < particle_fluids; ++f) h += ",held_p" + std::to_string(f);
    for (int l = 0; l < dye_layers; ++l) h += ",held_d" + std::to_string(l);
    h += ",fullness,mass,wetness,absorbed_particles,released_particles,refunded_particles,absorbed_dye,"
         "released_dye,spout\n";
    return h;
}

std::string player_csv_row(const PlayerRecord& r) {
    using interact::format_number;
    std::string row = std::to_string(r.frame);
    const auto add = [&](double v) {
        row += ',';
        row += format_number(v);
    };
    add(r.time);
    add(r.position.x);
    add(r.position.y);
    add(r.velocity.x);
    add(r.velocity.y);
    row += r.grounded ? ",1" : ",0";
    row += r.crouching ? ",1" : ",0";
    for (double h : r.held_particles) add(h);
    for (double h : r.held_dye) add(h);
    for (double v : {r.fullness, r.mass, r.wetness, r.absorbed_particles, r.released_particles, r.refunded_particles,
                     r.absorbed_dye, r.released_dye, r.spout})
        add(v);
    row += '\n';
    return row;
}

void write_player_csv(std::ostream& out, int particle_fluids, int dye_layers, std::span<const PlayerRecord> records) {
    for (const PlayerRecord& r : records)
        if (r.held_particles.size() != std::size_t(particle_fluids) || r.held_dye.size() != std::size_t(dye_layers))
            throw std::invalid_argument("player record of frame " + std::to_string(r.frame) + " has " +
                                        std::to_string(r.held_particles.size()) + " particle fluids and " +
                                        std::to_string(r.held_dye.size()) + " dye layers; the header has " +
                                        std::to_string(particle_fluids) + " and " + std::to_string(dye_layers));
    out << player_csv_header(particle_fluids, dye_layers);
    for (const PlayerRecord& r : records) out << player_csv_row(r);
}

}  // namespace slosh
