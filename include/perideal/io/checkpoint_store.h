#ifndef perideal_io_checkpoint_store_h
#define perideal_io_checkpoint_store_h

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace perideal
{
  namespace IO
  {
    /** One file of a checkpoint: its name in the folder, size and hash. */
    struct CheckpointFile
    {
      std::string   name;
      std::uint64_t size = 0;
      std::uint64_t hash = 0;
    };

    /**
     * The record that commits a checkpoint: written last (after every
     * process has closed its files), through a temporary name, into the
     * checkpoint's folder as "record". A folder without it, or whose files
     * do not match it, is not a checkpoint.
     */
    struct CheckpointRecord
    {
      /** The folder (set when read). */
      std::string                 folder;
      unsigned int                step        = 0;
      double                      time        = 0;
      unsigned int                n_processes = 0;
      std::vector<CheckpointFile> files;
      /** Every parameter of the run that wrote it, in ShortPRM format. */
      std::string parameters;

      /** The size and hash of @p name as recorded (an error if absent). */
      const CheckpointFile &
      file(const std::string &name) const;
    };

    /** The folder of the checkpoint after @p step under @p root. */
    std::string
    checkpoint_folder(const std::string &root, const unsigned int step);

    /** Commit a checkpoint: the record into @p record.folder. */
    void
    write_checkpoint_record(const CheckpointRecord &record);

    /** The record of the checkpoint in @p folder, with every file checked
     * against it (size and hash); throws Base::ArchiveError saying what is
     * wrong. */
    CheckpointRecord
    read_checkpoint_record(const std::string &folder);

    /**
     * The newest good checkpoint in @p directory: a run's output directory
     * (its checkpoints/ folder is searched), a folder of checkpoints, or one
     * checkpoint. Incomplete, truncated or foreign ones are skipped, each
     * with its reason in @p refused. Throws a std::runtime_error if none is
     * good.
     */
    CheckpointRecord
    find_newest_checkpoint(const std::string        &directory,
                           std::vector<std::string> &refused);

    /** Delete all but the newest @p keep complete checkpoints under
     * @p root, and the incomplete ones older than the newest complete. */
    void
    prune_checkpoints(const std::string &root, const unsigned int keep);

    /**
     * The parameters that must be the same to resume a run: all but those
     * of "Output" and "Simulation/End time". Returns the first of them,
     * in the order of @p checkpoint_prm, whose value differs, with both
     * values; an empty path if none.
     */
    struct ParameterDifference
    {
      std::string path, here, checkpoint;
    };
    ParameterDifference
    first_physics_difference(const std::string &checkpoint_prm,
                             const std::string &current_prm);
  } // namespace IO
} // namespace perideal

#endif
