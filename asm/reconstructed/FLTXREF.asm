* ====================================================================
* FLIGHT INT. X-REF -- RECONSTRUCTED (OURS, NOT 1975 TEXT).
* THE FLIGHT-PROGRAM VARIABLES THAT MAINMN1 AND MAINMN2 READ, AT THE
* ADDRESSES THE LISTINGS PROVE (THE ADRL WORDS OF PART 1 LINES
* 331-345 AND PART 2 LINES 172-174; 'ADD BUMPS' = A120 UNDER
* BASE $BASE8 IN PART 2 LINE 646). THE REST OF THE 0800-08FF BLOCK IS
* UNKNOWN AND NOT DEFINED. SCALES: APPENDIX A AND
* docs/kss-system.md#variable-table.
* ====================================================================
         ASECT
         ORG    X'0820'
BUMPS    DATA   0            RUNWAY-BUMPS HEAVE INCREMENT
         ORG    X'0851'
VCSAB    DATA   X'7FFF'      COS ALPHA BODY
         ORG    X'0853'
VCSB     DATA   X'7FFF'      COS BETA
         ORG    X'0855'
VCSPB    DATA   X'7FFF'      COS PITCH BODY
         ORG    X'0883'
VSNAB    DATA   0            SIN ALPHA BODY
         ORG    X'0885'
VSNB     DATA   0            SIN BETA
         ORG    X'0887'
VSNPB    DATA   0            SIN PITCH BODY
VSNRB    DATA   0            SIN ROLL BODY
         ORG    X'08B3'
VBOG     DATA   0            ON/OFF GROUND FLAG, NEGATIVE = ON GROUND
         ORG    X'08C5'
VHR      DATA   0            YAW RATE R, 1 RAD/SEC
VHRD     DATA   0            YAW ACCEL. R DOT, 2 RAD/SEC 2
         ORG    X'08D1'
VPR      DATA   0            PITCH RATE Q, 1 RAD/SEC
VPRD     DATA   0            PITCH ACCEL. Q DOT, 2 RAD/SEC 2
         ORG    X'08D5'
VRR      DATA   0            ROLL RATE P, 2 RAD/SEC
VRRD     DATA   0            ROLL ACCEL. P DOT, 4 RAD/SEC 2
         ORG    X'08E0'
VVXBP    DATA   0            GROUND SPEED (ONLY ZERO/NON-ZERO USED)
         END
