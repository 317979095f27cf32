#pragma once
// Writing results: PNG frame sequences (on a worker thread, so the GPU is not idle while
// images are encoded) and NumPy .npy arrays for --dump.
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "slosh/result.hpp"
#include "slosh/image.hpp"
#include "slosh/snapshot.hpp"

namespace slosh {

// "<dir>/frame_00042.png"
std::filesystem::path frame_path(const std::filesystem::path& dir, int frame);

// The files a run writes, which an output folder must not hold already (unless --overwrite)
// and which --overwrite removes: frame_*.png, frame_*.npy, obstacles_*.png, run.csv, run.json,
// grid_*.vti/.vtu, particles_*.vtp/.vtu, grid.pvd, particles.pvd. Nothing else is touched.
bool is_output_file(const std::filesystem::path& p);

// Checks, without changing anything, that `dir` can take a new frame sequence: the path is not
// empty; it is a writable folder, or missing with a writable folder as its nearest existing
// ancestor; and it holds no outputs (is_output_file) unless `overwrite`.
Result<bool> check_output_dir(const std::filesystem::path& dir, bool overwrite);
// check_output_dir, then creates the folder and removes the old frames it holds. Nothing
// else in the folder is touched.
Result<bool> prepare_output_dir(const std::filesystem::path& dir, bool overwrite);

// Writes frames as "<dir>/frame_NNNNN.png" (and an obstacle layer, when the image has one, as
// "<dir>/obstacles_NNNNN.png"). The folder is prepared (prepare_output_dir) when
// the first frame arrives, not before: a run that is refused or stops before its first frame
// creates and removes nothing.
class FrameWriter {
public:
    explicit FrameWriter(std::filesystem::path dir, bool overwrite = false, std::size_t max_queued = 4);
    ~FrameWriter();   // drains the queue
    // Queues an image; blocks while `max_queued` are waiting (back-pressure, bounded memory).
    void write(Image image);
    // Waits until every queued frame is on disk; returns the first error, if any.
    Result<int> close();

private:
    void run();
    std::filesystem::path dir_;
    bool overwrite_ = false, prepared_ = false;
    std::size_t max_queued_;
    std::mutex mutex_;
    std::condition_variable changed_;
    std::deque<Image> queue_;
    bool closing_ = false;
    int written_ = 0;
    std::string error_;
    std::thread worker_;
};

// Writes a little-endian float32 C-order array (NumPy format 1.0). Writes to a temporary
// name and renames, so a reader never sees half a file.
Result<bool> write_npy(const std::filesystem::path& path, const float* data,
                       const std::vector<std::size_t>& shape);

// A float32 array read from a .npy file.
struct NpyArray {
    std::vector<std::size_t> shape;
    std::vector<float> data;   // C order
};
// Reads a NumPy format 1.x/2.x file holding a little-endian float32 ('<f4') C-order array;
// any other dtype, Fortran order, a truncated or malformed file is an error naming the file
// (ErrorKind::Io) and what was found.
Result<NpyArray> read_npy(const std::filesystem::path& path);

// Writes every field of the snapshot as "<dir>/<stem>_<field>.npy", shape (H+2, W+2).
Result<bool> dump_grid(const std::filesystem::path& dir, const std::string& stem, const GridSnapshot& s);
// Writes "<dir>/<stem>_particles.npy", shape (N, 8): x, y, vx, vy, mass, fluid, density, pressure.
Result<bool> dump_particles(const std::filesystem::path& dir, const std::string& stem, const ParticleSnapshot& s);

}  // namespace slosh
