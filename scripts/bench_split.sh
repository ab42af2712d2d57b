# The bench's split of the CMU clips, by clip (paths under ../shared/data), sourced by
# scripts/bench_wide.sh and by scripts/build_arm_prior.sh, which learns from the tune half only.
# Each half holds walks, runs, jumps, dance,
# sports and one odd motion. other/cc_base_iclone is left out: its retargeted skeleton's joint
# names are not read. 60_10 and 61_10 play at the BVH header's 120 fps, twice their true speed.
TUNE=(mocap/cmu_dazfriendly/02_01 mocap/cmu_dazfriendly/07_01 mocap/cmu_mbfriendly/12_03
      mocap/cmu_mbfriendly/131_01 mocap/cmu_dazfriendly/02_03 mocap/cmu_dazfriendly/09_01
      mocap/cmu_dazfriendly/13_11 mocap/cmu_asfnames/16_01
      mocap_more/cmu_dazfriendly/07_08 mocap_more/cmu_dazfriendly/08_04
      mocap_more/cmu_dazfriendly/16_15 mocap_more/cmu_dazfriendly/09_09
      mocap_more/cmu_dazfriendly/13_40 mocap_more/cmu_dazfriendly/05_15
      mocap_more/cmu_dazfriendly/61_10 mocap_more/cmu_dazfriendly/135_07
      mocap_more/cmu_dazfriendly/10_02 mocap_more/cmu_mbfriendly/13_26)
CHECK=(mocap_more/cmu_dazfriendly/02_02 mocap_more/cmu_dazfriendly/03_02
       mocap_more/cmu_dazfriendly/07_05 mocap_more/cmu_dazfriendly/08_05
       mocap_more/cmu_dazfriendly/08_11 mocap_more/cmu_dazfriendly/16_31
       mocap_more/cmu_dazfriendly/09_02 mocap_more/cmu_dazfriendly/16_36
       mocap_more/cmu_mbfriendly/49_04 mocap_more/cmu_dazfriendly/13_13
       mocap_more/cmu_dazfriendly/13_32 mocap_more/cmu_dazfriendly/13_42
       mocap_more/cmu_dazfriendly/05_14 mocap_more/cmu_dazfriendly/60_10
       mocap_more/cmu_dazfriendly/94_07 mocap_more/cmu_dazfriendly/135_04
       mocap_more/cmu_dazfriendly/135_09 mocap_more/cmu_mbfriendly/01_03)
