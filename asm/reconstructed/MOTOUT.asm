* ====================================================================
* MOTOUT -- RECONSTRUCTION, NOT 1975 CODE.
* THE MOTION OUTPUT PROGRAM OF THE KSS SYSTEM IS LOST. WHAT THE REPORT
* SAYS OF IT:
*   SECTION 2    "THE ACTUATOR EXTENSION TRANSFORMATION ROUTINE
*                TRANSFORMS THE SIX COMPENSATED POSITION COMMANDS INTO
*                THE LENGTH OF THE SERVO-ACTUATORS", FIG. 2 BLOCK 13.
*   PART 2       629-634 'SUMMATION OF OUTPUTS TO MOTION OUTPUT
*                PROGRAM': THE SIX COMMANDS TO MOTION-6..MOTION-1;
*                636-639 'RESTORE BASE FOR OUTPUT PROGRAM' (B = 0800);
*                645-647 BUMPS ADDED TO MZ = MOTION-4; 656 'ADRL MOTION
*                FOR OUTPUT PROGRAM'. PART 3 55: 'COMPENSATED SIGNALS
*                TO MOTION OUTPUT'.
*   TABLE 1      THE LIMITS OF THE BASE; SECTION 12: ITS SECOND-ORDER
*                LAG, WHICH THE LEAD TERMS OF MAINMN2 COMPENSATE.
* OURS: RUN BY THE EXECUTIVE AFTER MAINMN2 IN EVERY FRAME (EXEC.ASM),
* EXIT BY 'B *PROGRETN' LIKE THE OTHER PROGRAMS; B IS NOT USED. IT
* READS THE MOTION OUTPUT BLOCK (MXC MYC MZ MYAWC MPITCHC MROLLC) AND
* FOR EACH LEG I FORMS, IN FIXED POINT, THE LEG VECTOR
*   D(I) = P + R Q(I) - B(I)   (P = MXC MYC MZ, R = RZ(PSI) RY(THE)
*                              RX(PHI) FROM LOOKY, EQS. 7.1-7.3)
* IN 32 BITS, ITS SQUARED LENGTH S FROM 16-BIT COMPONENTS, AND THE
* LENGTH BY NEWTON'S METHOD WITH DIV (A SIGMA 2 HAS NO SQUARE ROOT):
* 3 STEPS FROM LEGZERO, THE FIRST OF THEM THE TANGENT. THE LENGTH IS
* LIMITED TO THE STROKE (A CUSHION ZONE OF HALF RATE BEFORE A SOFT STOP
* INSIDE EACH END) AND TO THE LEG SPEED, AND STORED AS THE ACTUATOR
* WORD MLEG(I): THE EXTENSION FROM LEGZERO, B0 OF 1 M (THE D/A WORD).
* THE GEOMETRY IS THE CONSTANTS BLOCK BELOW, WRITTEN FROM THE BASE'S
* DATA FILE BY TOOLS/MOTOUT_CONSTANTS.PY (DO NOT EDIT IT BY HAND).
* WORD FORMATS, LIMITS, ACCURACY: KSS747/MOTOUT.PY, DOCS/SOURCES.MD.
* ====================================================================
*#XREF EXTXREF.asm
         DEF    MOTOUT
         DEF    MLEG1,MLEG2,MLEG3,MLEG4,MLEG5,MLEG6
         DEF    MLEGR1,MLEGR2,MLEGR3,MLEGR4,MLEGR5,MLEGR6
         REF    MOTION
         CSECT
*
*        THE MOTION OUTPUT BLOCK, AND WHAT IS FORMED FROM IT
*
CMDX     DATA   0            MXC   (11.3952 M)
CMDY     DATA   0            MYC   (11.3952 M)
CMDZ     DATA   0            MZ    (49.854 M)
CMDPSI   DATA   0            MYAWC (1 RAD)
CMDTHE   DATA   0            MPITCHC
CMDPHI   DATA   0            MROLLC
ARG      DATA   0            ANGLE/PI FOR LOOKY
SPSI     DATA   0            SINES AND COSINES (B0)
CPSI     DATA   0
STHE     DATA   0
CTHE     DATA   0
SPHI     DATA   0
CPHI     DATA   0
T1       DATA   0            COS(PSI) SIN(THE)
T2       DATA   0            SIN(PSI) SIN(THE)
HALF     DATA   X'8000'      ROUNDING
         ADRL   MOTION       THE MOTION OUTPUT BLOCK (EXEC.ASM)
*
*        MOTION OUTPUT PROGRAM: ENTRY
*
MOTOUT   LDX    M6
         LDA    MOTION,1     THE BLOCK (VIA ADRL)
         STA    CMDX+6,1
         BIX    $-2
*
*        TRANSLATIONS P IN 2**-25 M, 32 BITS
*
         LDA    CMDX
         MUL    KXY
         SARD   1
         STA    PXL
         RCPY   E,A
         STA    PXH
         LDA    CMDY
         MUL    KXY
         SARD   1
         STA    PYL
         RCPY   E,A
         STA    PYH
         LDA    CMDZ
         MUL    KZ
         SALD   1
         STA    PZL
         RCPY   E,A
         STA    PZH
*
*        SINES AND COSINES: ARGUMENT ROUND(ANGLE/PI), B0
*
         LDA    CMDPSI
         MUL    K1PI
         ADD    HALF
         RADDC  Z,E          E = ROUND(ANGLE/PI)
         RCPY   E,A
         STA    ARG
         RCPYI  P,L
         B      *LOOKYSIN
         STA    SPSI
         LDA    ARG
         RCPYI  P,L
         B      *LOOKYCOS
         STA    CPSI
         LDA    CMDTHE
         MUL    K1PI
         ADD    HALF
         RADDC  Z,E
         RCPY   E,A
         STA    ARG
         RCPYI  P,L
         B      *LOOKYSIN
         STA    STHE
         LDA    ARG
         RCPYI  P,L
         B      *LOOKYCOS
         STA    CTHE
         LDA    CMDPHI
         MUL    K1PI
         ADD    HALF
         RADDC  Z,E
         RCPY   E,A
         STA    ARG
         RCPYI  P,L
         B      *LOOKYSIN
         STA    SPHI
         LDA    ARG
         RCPYI  P,L
         B      *LOOKYCOS
         STA    CPHI
*
*        THE ROTATION MATRIX R = RZ(PSI) RY(THE) RX(PHI), B0
*
         LDA    CPSI
         MUL    CTHE
         SALD   1
         RCPY   E,A
         STA    R11          COS PSI COS THE
         LDA    SPSI
         MUL    CTHE
         SALD   1
         RCPY   E,A
         STA    R21          SIN PSI COS THE
         LDA    STHE
         RCPYI  *A,A
         STA    R31          -SIN THE
         LDA    CTHE
         MUL    SPHI
         SALD   1
         RCPY   E,A
         STA    R32          COS THE SIN PHI
         LDA    CTHE
         MUL    CPHI
         SALD   1
         RCPY   E,A
         STA    R33          COS THE COS PHI
         LDA    CPSI
         MUL    STHE
         SALD   1
         RCPY   E,A
         STA    T1
         LDA    SPSI
         MUL    STHE
         SALD   1
         RCPY   E,A
         STA    T2
         LDA    T1
         MUL    SPHI
         SALD   1
         RCPY   E,T
         LDA    SPSI
         MUL    CPHI
         SALD   1
         RADDI  *E,T
         RCPY   T,A
         STA    R12          T1 SIN PHI - SIN PSI COS PHI
         LDA    T1
         MUL    CPHI
         SALD   1
         RCPY   E,T
         LDA    SPSI
         MUL    SPHI
         SALD   1
         RADD   E,T
         RCPY   T,A
         STA    R13          T1 COS PHI + SIN PSI SIN PHI
         LDA    T2
         MUL    SPHI
         SALD   1
         RCPY   E,T
         LDA    CPSI
         MUL    CPHI
         SALD   1
         RADD   E,T
         RCPY   T,A
         STA    R22          T2 SIN PHI + COS PSI COS PHI
         LDA    T2
         MUL    CPHI
         SALD   1
         RCPY   E,T
         LDA    CPSI
         MUL    SPHI
         SALD   1
         RADDI  *E,T
         RCPY   T,A
         STA    R23          T2 COS PHI - COS PSI SIN PHI
         LDX    M6           LEG INDEX -6..-1
         B      LEGLOOP
*
*        THE MATRIX, THE TRANSLATIONS, THE WORK WORDS OF A LEG
*
R11      DATA   0
R12      DATA   0
R13      DATA   0
R21      DATA   0
R22      DATA   0
R23      DATA   0
R31      DATA   0
R32      DATA   0
R33      DATA   0
PXH      DATA   0            P, 2**-25 M (H, L)
PXL      DATA   0
PYH      DATA   0
PYL      DATA   0
PZH      DATA   0
PZL      DATA   0
VL       DATA   0            LOW HALF OF A LEG VECTOR SUM
DX       DATA   0            LEG VECTOR, B0 OF 4 M
DY       DATA   0
DZ       DATA   0
SH       DATA   0            S = DX**2+DY**2+DZ**2, 2**-25 M**2
SL       DATA   0
TMP      DATA   0
* ---- CONSTANTS: WRITTEN BY TOOLS/MOTOUT_CONSTANTS.PY, DO NOT EDIT ----
*        SCALES OF THE BLOCK (KSS747/VARIABLES.PY)
KXY      DATA   23337                    11.3952 * 2**11: X, Y TO 2**-25 M
KZ       DATA   25525                    49.854 * 2**9: Z TO 2**-25 M
K1PI     DATA   20861                    2**16/PI: ANGLE TO ANGLE/PI
*        BASE: KSS747/DATA/KSS747_BASE.JSON
*        PLATFORM JOINTS Q(I) IN THE PLATFORM FRAME, B0 OF 2 M, LEGS 1-6
JQX      DATA   -11732,25050,25050,-11732,-23054,-23054
JQY      DATA   -27773,-6536,6536,27773,21237,-21237
JQZ      DATA   -2480,-2480,-2480,-2480,-2480,-2480
*        -B(I) + 2**11: BASE JOINTS IN O(E), 2**-25 M, 32 BITS (H, L)
JBXH     DATA   -225,-783,-783,-225,1311,1311
JBXL     DATA   X'2492',X'34E5',X'34E5',X'2492',X'FC5F',X'FC5F'
JBYH     DATA   1209,887,-888,-1210,-323,322
JBYL     DATA   X'73DD',X'53F5',X'BC0B',X'9C23',X'E818',X'27E8'
JBZH     DATA   -1079,-1079,-1079,-1079,-1079,-1079
JBZL     DATA   X'1C10',X'1C10',X'1C10',X'1C10',X'1C10',X'1C10'
*        LEGZERO (MID-STROKE, 2**-13 M) AND ITS SQUARE (2**-27 M**2)
LEGZERO  DATA   21799                    2.6610107 M
C2H      DATA   14501
C2L      DATA   X'D7E2'
*        THE RANGE OF S = D**2 (HIGH WORD, 2**-9 M**2)
SLOH     DATA   1697                     (1.8206 M)**2
SHIH     DATA   6276                     (3.5011 M)**2
*        LIMITS, ACTUATOR WORDS (2**-15 M FROM LEGZERO)
KLO      DATA   -19343                   LOWER KNEE
SLO      DATA   -22620                   LOWER STOP
KHI      DATA   19344                    UPPER KNEE
SHI      DATA   22621                    UPPER STOP
DMAX     DATA   1283                     LEG SPEED * 50 MS
DMAX2    DATA   2566
*        THE ACTUATOR WORDS (D/A), AT THE NEUTRAL POSE BEFORE FRAME 0
MLEG1    DATA   -1239
MLEG2    DATA   -1239
MLEG3    DATA   -1239
MLEG4    DATA   -1239
MLEG5    DATA   -1239
MLEG6    DATA   -1239
*        THE TRANSFORMED LENGTHS BEFORE THE LIMITS
MLEGR1   DATA   -1239
MLEGR2   DATA   -1239
MLEGR3   DATA   -1239
MLEGR4   DATA   -1239
MLEGR5   DATA   -1239
MLEGR6   DATA   -1239
* ---- END OF CONSTANTS ----
*
*        ONE LEG: X1 = I - 7
*
*        X: D = R11 QX + R12 QY + R13 QZ + PX - BX
*
LEGLOOP  LDA    R11
         MUL    JQX+6,1      E:A = R11 QX (2**-29 M)
         STA    VL
         RCPY   E,T
         LDA    R12
         MUL    JQY+6,1
         ADD    VL
         STA    VL
         RADDC  E,T
         LDA    R13
         MUL    JQZ+6,1
         ADD    VL
         RADDC  E,T
         RCPY   T,E          E:A = (R Q)X
         SARD   4            2**-25 M
         ADD    JBXL+6,1     - BX + 2**11
         STA    VL
         LDA    JBXH+6,1
         RADDC  A,E
         LDA    VL
         ADD    PXL          + PX
         STA    VL
         LDA    PXH
         RADDC  A,E
         LDA    VL
         RD     X'C0'        RESET OVERFLOW
         SALD   4            E = DX, ROUNDED
         BNO    $+2
         B      LONGLEG      OV: |DX| >= 4 M
         RCPY   E,A
         STA    DX
         MUL    DX           DX**2, 2**-26 M**2
         SARD   1
         STA    SL
         RCPY   E,A
         STA    SH
*
*        Y
*
         LDA    R21
         MUL    JQX+6,1
         STA    VL
         RCPY   E,T
         LDA    R22
         MUL    JQY+6,1
         ADD    VL
         STA    VL
         RADDC  E,T
         LDA    R23
         MUL    JQZ+6,1
         ADD    VL
         RADDC  E,T
         RCPY   T,E
         SARD   4
         ADD    JBYL+6,1
         STA    VL
         LDA    JBYH+6,1
         RADDC  A,E
         LDA    VL
         ADD    PYL
         STA    VL
         LDA    PYH
         RADDC  A,E
         LDA    VL
         RD     X'C0'
         SALD   4
         BNO    $+2
         B      LONGLEG
         RCPY   E,A
         STA    DY
         MUL    DY
         SARD   1
         ADD    SL
         STA    SL
         LDA    SH
         RADDC  E,A
         STA    SH
*
*        Z
*
         LDA    R31
         MUL    JQX+6,1
         STA    VL
         RCPY   E,T
         LDA    R32
         MUL    JQY+6,1
         ADD    VL
         STA    VL
         RADDC  E,T
         LDA    R33
         MUL    JQZ+6,1
         ADD    VL
         RADDC  E,T
         RCPY   T,E
         SARD   4
         ADD    JBZL+6,1
         STA    VL
         LDA    JBZH+6,1
         RADDC  A,E
         LDA    VL
         ADD    PZL
         STA    VL
         LDA    PZH
         RADDC  A,E
         LDA    VL
         RD     X'C0'
         SALD   4
         BNO    $+2
         B      LONGLEG
         RCPY   E,A
         STA    DZ
         MUL    DZ
         SARD   1
         ADD    SL
         STA    SL
         LDA    SH
         RADDC  E,A
         STA    SH
*
*        HOLD S WITHIN THE TRANSFORM'S RANGE
*
         CP     SLOH
         BNO    NOTSHORT     S >= ITS LEAST VALUE
         LDA    SLOH
         B      CLAMPED
NOTSHORT CP     SHIH
         BNO    LONGLEG      S >= ITS LARGEST VALUE
         B      SQUARED
LONGLEG  LDA    SHIH
CLAMPED  STA    SH
         RCPY   Z,A
         STA    SL
*
*        S' = 4 S - LEGZERO**2 (2**-27 M**2); NEWTON FROM L = LEGZERO
*
SQUARED  LDA    SH
         RCPY   A,E
         LDA    SL
         SALD   2
         SUB    C2L
         STA    SPL
         LDA    C2H
         RADDC  *A,E         E = E - C2H - BORROW
         RCPY   E,A
         STA    SPH
         RCPY   Z,A
         STA    DL
         RCPYI  P,L
         B      NEWTON
         RCPYI  P,L
         B      NEWTON
         RCPYI  P,L
         B      NEWTON
*
*        THE LIMITS: CUSHION ZONES AND SOFT STOPS, THEN THE LEG SPEED
*
         LDA    DL
         STA    MLEGR1+6,1   THE TRANSFORMED LENGTH
         CP     KHI
         BNO    CUSHHI       AT OR PAST THE UPPER KNEE
         CP     KLO
         BNO    SPEED        BETWEEN THE KNEES
         SUB    KLO          LOWER CUSHION: KLO + (L - KLO)/2
         SARS   1
         ADD    KLO
         CP     SLO
         BNO    SPEED
         LDA    SLO          NOT PAST THE LOWER STOP
         B      SPEED
CUSHHI   SUB    KHI          UPPER CUSHION: KHI + (L - KHI)/2
         SARS   1
         ADD    KHI
         CP     SHI
         BNO    ATSTOP
         B      SPEED
ATSTOP   LDA    SHI          NOT PAST THE UPPER STOP
SPEED    STA    TMP
         LDA    MLEG1+6,1    LAST FRAME'S WORD
         ADD    DMAX
         CP     TMP
         BNO    NOTUP        LAST + DMAX >= L
         B      STORE
NOTUP    SUB    DMAX2
         CP     TMP
         BNO    STORE        LAST - DMAX >= L
         LDA    TMP
STORE    STA    MLEG1+6,1    THE ACTUATOR WORD
         BIX    LEGLOOP
         B      *PROGRETN    EXIT
*
*        THE WORK WORDS OF THE SQUARE ROOT
*
SPH      DATA   0            4 S - LEGZERO**2, 2**-27 M**2
SPL      DATA   0
DL       DATA   0            L - LEGZERO, 2**-15 M
NL       DATA   0
DEN      DATA   0            2 L, 2**-12 M
*
*        ONE NEWTON STEP: DL = DL + (S - L**2) / (2 L), L = LEGZERO + DL
*
NEWTON   LDA    DL
         SARS   2            DL / 4: 2**-13 M
         ADD    LEGZERO
         STA    DEN          2 L IN 2**-12 M
         LDA    DL
         MUL    DL           DL**2, 2**-30 M**2
         SARD   3            2**-27 M**2
         STA    NL
         RCPY   E,T
         LDA    DL
         MUL    LEGZERO      2 LEGZERO DL, 2**-27 M**2
         ADD    NL
         RADDC  E,T          T:A = L**2 - LEGZERO**2
         STA    NL
         LDA    SPL
         SUB    NL
         STA    NL
         LDA    SPH
         RADDC  *T,A         A = SPH - T - BORROW
         RCPY   A,E
         LDA    NL           E:A = S - L**2
         DIV    DEN          A = (S - L**2) / (2 L), 2**-15 M
         ADD    DL
         STA    DL
         RCPY   L,P          RETURN
         END
